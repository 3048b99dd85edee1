//! JSON read back without losing a bit: serde_json's default float parser
//! can land one unit in the last place away from the written value, so
//! records that are read, merged and written again (`indoorsim merge`,
//! Python's `save_jsonl`) would drift. [`parse_exact`] reads every number
//! from its own text with Rust's correctly rounded `str::parse`, which
//! inverts the shortest round-trip form serde_json and Python write.
//!
//! ```
//! use indoorsim_sim::exact_json::parse_exact;
//! let value = parse_exact(r#"{"a":1.2981321521706097,"seed":18446744073709551615,"b":[null,-2.5e-7]}"#).unwrap();
//! assert_eq!(value["a"].as_f64(), Some(1.2981321521706097));
//! assert_eq!(value["seed"].as_u64(), Some(u64::MAX));
//! assert_eq!(value["b"][1].as_f64(), Some(-2.5e-7));
//! ```

use std::fmt;

use serde::Deserialize;
use serde::de::{Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::value::RawValue;
use serde_json::{Map, Number, Value};

/// Parses JSON `text` into a [`Value`] whose numbers are exactly the ones written.
pub fn parse_exact(text: &str) -> Result<Value, serde_json::Error> {
    let raw: &RawValue = serde_json::from_str(text)?;
    exact(raw)
}

/// The value of one raw JSON value, recursively.
fn exact(raw: &RawValue) -> Result<Value, serde_json::Error> {
    let text = raw.get().trim();
    match text.as_bytes().first() {
        Some(b'{') => {
            let Pairs(pairs) = serde_json::from_str(text)?;
            let mut map = Map::new();
            for (key, value) in pairs {
                map.insert(key, exact(value)?);
            }
            Ok(Value::Object(map))
        }
        Some(b'[') => {
            let items: Vec<&RawValue> = serde_json::from_str(text)?;
            Ok(Value::Array(items.into_iter().map(exact).collect::<Result<_, _>>()?))
        }
        Some(b'-' | b'0'..=b'9') => Ok(Value::Number(number(text)?)),
        _ => serde_json::from_str(text),
    }
}

/// A JSON number from its text: an integer when it is one that fits, else
/// the correctly rounded `f64`.
fn number(text: &str) -> Result<Number, serde_json::Error> {
    if let Ok(n) = text.parse::<u64>() {
        return Ok(n.into());
    }
    if let Ok(n) = text.parse::<i64>() {
        return Ok(n.into());
    }
    let bad = || <serde_json::Error as serde::de::Error>::custom(format!("bad number {text}"));
    let value: f64 = text.parse().map_err(|_| bad())?;
    Number::from_f64(value).ok_or_else(bad)
}

/// An object's members in order, values left raw.
struct Pairs<'a>(Vec<(String, &'a RawValue)>);

impl<'de: 'a, 'a> Deserialize<'de> for Pairs<'a> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct PairsVisitor;
        impl<'de> Visitor<'de> for PairsVisitor {
            type Value = Pairs<'de>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut access: A) -> Result<Self::Value, A::Error> {
                let mut pairs = Vec::new();
                while let Some(pair) = access.next_entry::<String, &'de RawValue>()? {
                    pairs.push(pair);
                }
                Ok(Pairs(pairs))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, _: A) -> Result<Self::Value, A::Error> {
                Err(serde::de::Error::custom("expected a JSON object"))
            }
        }
        deserializer.deserialize_map(PairsVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_float_reads_back_to_its_bits() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let value = f64::from_bits(state);
            if !value.is_finite() {
                continue;
            }
            let text = serde_json::to_string(&serde_json::json!({ "x": value, "n": [value] })).unwrap();
            let back = parse_exact(&text).unwrap();
            assert_eq!(back["x"].as_f64().unwrap().to_bits(), value.to_bits(), "{text}");
            assert_eq!(back["n"][0].as_f64().unwrap().to_bits(), value.to_bits(), "{text}");
        }
    }

    #[test]
    fn strings_nulls_and_errors() {
        let value = parse_exact(r#"{"s":"a\"b","n":null,"t":true,"o":{}}"#).unwrap();
        assert_eq!(value["s"], "a\"b");
        assert!(value["n"].is_null() && value["t"] == true && value["o"].as_object().unwrap().is_empty());
        assert!(parse_exact("{\"a\":").is_err());
        assert!(parse_exact("{} x").is_err());
    }
}
