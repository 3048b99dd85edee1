//! Python bindings of indoorsim, built by maturin as `indoorsim._indoorsim`.
