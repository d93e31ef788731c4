//! Writes sample pictures for a visual check:
//! `cargo run -p safenav-io --example render_look [OUT_DIR]` (default `/tmp`).
//!
//! - `safenav-render-small.{png,svg}`: a 20 x 20 grid of 0.2 m cells with obstacle blocks and two
//!   overlaid paths;
//! - `safenav-render-turtlebot3.{png,svg}`: the ROS turtlebot3 world map, if
//!   `../shared/data/ros/turtlebot3_world.pgm` is found (decoded here ad hoc, not by a loader);
//! - `safenav-render-{warehouse,willow-full}.{png,svg}`: two large maps, with timings;
//! - `safenav-render-panels.png`: the first two side by side.
//!
//! The PGM maps are thresholded ad hoc (< 100 occupied, 205 unknown, else free) with their YAML's
//! resolution and origin typed in: this is a look test, not a map loader.

use std::path::{Path, PathBuf};

use safenav::{Cell, CellState, OccupancyGrid, Point2};
use safenav_io::{
    FigureMarker, FigurePath, PlanFigure, RenderOptions, render_panels_png, render_png, render_svg,
};

fn small_grid() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).expect("grid");
    let blocks = [
        (3, 3, 4, 6),
        (9, 0, 11, 12),
        (14, 10, 17, 13),
        (5, 14, 12, 16),
    ];
    for (x0, y0, x1, y1) in blocks {
        for y in y0..y1 {
            for x in x0..x1 {
                g.set(Cell::new(x, y), CellState::Occupied).expect("cell");
            }
        }
    }
    for x in 16..20 {
        g.set(Cell::new(x, 19), CellState::Unknown).expect("cell");
    }
    g
}

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

fn small_figure(grid: &OccupancyGrid) -> PlanFigure<'_> {
    let mut f = PlanFigure::new(grid);
    f.title = Some("20 x 20, 0.2 m cells".into());
    f.start = Some(p(0.3, 0.3));
    f.goal = Some(p(3.7, 3.7));
    let astar = vec![
        p(0.3, 0.3),
        p(1.5, 1.5),
        p(1.7, 2.3),
        p(2.3, 2.7),
        p(2.5, 2.9),
        p(3.3, 2.9),
        p(3.7, 3.7),
    ];
    let mut a = FigurePath::new("traditional A*", astar);
    a.dashed = true;
    let improved = vec![p(0.3, 0.3), p(1.7, 2.5), p(3.5, 2.5), p(3.7, 3.7)];
    let mut b = FigurePath::new("improved A* (L = 0.2 m)", improved.clone());
    b.key_nodes = improved;
    f.paths = vec![a, b];
    f.markers = vec![FigureMarker::new("local goal", p(1.7, 2.5))];
    f
}

fn pgm_grid(path: &Path, resolution_m: f64, origin: Point2) -> Option<OccupancyGrid> {
    let img = image::open(path).ok()?.to_luma8();
    let (w, h) = (img.width() as usize, img.height() as usize);
    let mut cells = Vec::with_capacity(w * h);
    for y in 0..h {
        // Image rows are top-down; grid row 0 is the bottom.
        for x in 0..w {
            let v = img.get_pixel(x as u32, (h - 1 - y) as u32).0[0];
            cells.push(match v {
                0..100 => CellState::Occupied,
                205 => CellState::Unknown,
                _ => CellState::Free,
            });
        }
    }
    OccupancyGrid::from_cells(w, h, resolution_m, origin, cells).ok()
}

fn main() {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "/tmp".into()));
    let opts = RenderOptions::default();
    let small = small_grid();
    let fig = small_figure(&small);
    let write = |name: &str, bytes: &[u8]| {
        let path = out.join(name);
        std::fs::write(&path, bytes).expect("write");
        println!("wrote {} ({} bytes)", path.display(), bytes.len());
    };
    write(
        "safenav-render-small.png",
        &render_png(&fig, &opts).expect("png"),
    );
    write(
        "safenav-render-small.svg",
        render_svg(&fig, &opts).as_bytes(),
    );

    let ros = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/ros");
    let pgm = ros.join("turtlebot3_world.pgm");
    let Some(tb) = pgm_grid(&pgm, 0.05, p(-10.0, -10.0)) else {
        println!("{} not found: skipped the real map", pgm.display());
        return;
    };
    let mut f = PlanFigure::new(&tb);
    f.title = Some("turtlebot3_world".into());
    f.start = Some(p(-2.0, -0.5));
    f.goal = Some(p(2.0, 0.5));
    let path = vec![
        p(-2.0, -0.5),
        p(-1.1, -1.6),
        p(0.6, -1.6),
        p(1.6, -0.6),
        p(2.0, 0.5),
    ];
    let mut fp = FigurePath::new("improved A*", path.clone());
    fp.key_nodes = path;
    f.paths = vec![fp];
    write(
        "safenav-render-turtlebot3.png",
        &render_png(&f, &opts).expect("png"),
    );
    write(
        "safenav-render-turtlebot3.svg",
        render_svg(&f, &opts).as_bytes(),
    );
    for (name, resolution_m, origin) in [
        ("warehouse", 0.03, p(-15.1, -25.0)),
        ("willow-full", 0.1, p(0.0, 0.0)),
    ] {
        if let Some(g) = pgm_grid(&ros.join(format!("{name}.pgm")), resolution_m, origin) {
            let mut f = PlanFigure::new(&g);
            f.title = Some(name.into());
            let t = std::time::Instant::now();
            let svg = render_svg(&f, &opts);
            let t_svg = t.elapsed();
            let t = std::time::Instant::now();
            let png = render_png(&f, &opts).expect("png");
            println!(
                "{name}: {} x {} cells, svg {t_svg:?} png {:?}",
                g.width(),
                g.height(),
                t.elapsed()
            );
            write(&format!("safenav-render-{name}.svg"), svg.as_bytes());
            write(&format!("safenav-render-{name}.png"), &png);
        }
    }
    write(
        "safenav-render-panels.png",
        &render_panels_png(&[fig, f], 2, &opts).expect("png"),
    );
}
