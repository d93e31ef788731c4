//! `safenav scenarios`: the built-in scenarios.

use safenav_io::builtin_scenarios;

pub fn run() -> anyhow::Result<()> {
    for (name, scenario) in builtin_scenarios() {
        let s = scenario?;
        let g = &s.map.grid;
        outln!(
            "builtin:{name:<24} {}x{} cells of {} m, start ({:.2}, {:.2}) m, goal ({:.2}, {:.2}) m",
            g.width(),
            g.height(),
            g.resolution_m(),
            s.start.x,
            s.start.y,
            s.goal.x,
            s.goal.y
        )?;
        outln!("    {}", s.description)?;
    }
    Ok(())
}
