//! `indoorsim merge`: shards of one benchmark joined into one unsharded run's output.

use std::io::Write;

use indoorsim_sim::{BenchFile, merge_shards};

use crate::args::MergeArgs;
use crate::atomic::OutputFile;

pub(crate) fn run(args: MergeArgs) -> anyhow::Result<()> {
    let files = args
        .shards
        .iter()
        .map(|path| Ok((path.display().to_string(), BenchFile::load(path)?)))
        .collect::<Result<Vec<_>, indoorsim_sim::RecordsError>>()?;
    let jsonl = merge_shards(&files)?.to_jsonl();
    match args.output.as_deref() {
        Some(path) => {
            let mut out = OutputFile::create(path)?;
            out.write_all(jsonl.as_bytes())?;
            out.commit()?;
        }
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(jsonl.as_bytes())?;
            stdout.flush()?;
        }
    }
    Ok(())
}
