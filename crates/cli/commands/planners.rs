//! `indoorsim planners`.

pub(crate) fn run<T>(_args: T) -> anyhow::Result<()> {
    Err(crate::output::bad_input("not implemented yet"))
}
