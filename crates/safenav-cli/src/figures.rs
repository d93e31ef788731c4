//! Writing plan figures (SVG + PNG) to an output directory.

use std::path::Path;

use anyhow::Result;
use safenav::{OccupancyGrid, Point2};
use safenav_io::{FigurePath, PlanFigure, RenderOptions, render_png, render_svg};

use crate::output::{create_out_dir, write_output};

/// One path to draw: label, polyline and key nodes (world metres).
pub struct DrawnPath {
    pub label: String,
    pub points: Vec<Point2>,
    pub key_nodes: Vec<Point2>,
}

/// Writes `<stem>.svg` and `<stem>.png` in `dir` with every path overlaid; returns both paths.
pub fn write_plan_figure(
    dir: &Path,
    stem: &str,
    grid: &OccupancyGrid,
    title: &str,
    start: Point2,
    goal: Point2,
    paths: &[DrawnPath],
) -> Result<[std::path::PathBuf; 2]> {
    create_out_dir(dir)?;
    let mut fig = PlanFigure::new(grid);
    fig.title = Some(title.to_string());
    fig.start = Some(start);
    fig.goal = Some(goal);
    for p in paths {
        let mut fp = FigurePath::new(p.label.clone(), p.points.clone());
        fp.key_nodes = p.key_nodes.clone();
        fig.paths.push(fp);
    }
    let options = RenderOptions::default();
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    write_output(&svg, render_svg(&fig, &options))?;
    write_output(&png, render_png(&fig, &options)?)?;
    Ok([svg, png])
}
