//! The `safenav` command-line tool.

fn main() {}
