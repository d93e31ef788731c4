//! Rendering: SVG structure and determinism, the world -> pixel flip, PNG content, edge cases.

use std::time::Instant;

use safenav::{Cell, CellState, OccupancyGrid, Point2};
use safenav_io::{
    FigureMarker, FigurePath, PALETTE, PlanFigure, RenderError, RenderOptions, Rgb,
    auto_pixels_per_cell, pixel_from_world, render_panels_png, render_panels_svg, render_png,
    render_svg,
};

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

/// 20 x 20 cells of 0.2 m at the origin, a 3 x 3 block at cells (4..7, 4..7), unknown row 19.
fn small_grid() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(20, 20, 0.2, p(0.0, 0.0)).unwrap();
    for y in 4..7 {
        for x in 4..7 {
            g.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
    }
    for x in 0..20 {
        g.set(Cell::new(x, 19), CellState::Unknown).unwrap();
    }
    g
}

fn two_path_figure(grid: &OccupancyGrid) -> PlanFigure<'_> {
    let mut f = PlanFigure::new(grid);
    f.title = Some("two paths".into());
    f.start = Some(p(0.3, 0.3));
    f.goal = Some(p(3.7, 3.5));
    // Along the centres of row 10 (y = 2.1 m), then up.
    let mut a = FigurePath::new(
        "traditional A*",
        vec![p(0.3, 0.3), p(0.3, 2.1), p(3.7, 2.1), p(3.7, 3.5)],
    );
    a.key_nodes = vec![p(0.3, 2.1), p(3.7, 2.1)];
    let mut b = FigurePath::new("improved A*", vec![p(0.3, 0.3), p(3.7, 3.5)]);
    b.dashed = true;
    f.paths = vec![a, b];
    f.markers = vec![FigureMarker::new("local goal 1", p(1.5, 1.5))];
    f
}

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("SVG is not well-formed: {e}"))
}

fn attr(node: roxmltree::Node<'_, '_>, name: &str) -> f64 {
    node.attribute(name)
        .unwrap_or_else(|| panic!("missing attribute {name}"))
        .parse()
        .unwrap()
}

fn decode(png: &[u8]) -> image::RgbaImage {
    image::load_from_memory(png)
        .expect("PNG decodes")
        .to_rgba8()
}

fn pixel(img: &image::RgbaImage, (x, y): (f64, f64)) -> [u8; 4] {
    img.get_pixel(x as u32, y as u32).0
}

fn close(a: [u8; 4], b: Rgb, tol: i32) -> bool {
    (i32::from(a[0]) - i32::from(b.0)).abs() <= tol
        && (i32::from(a[1]) - i32::from(b.1)).abs() <= tol
        && (i32::from(a[2]) - i32::from(b.2)).abs() <= tol
}

#[test]
fn svg_is_well_formed_and_has_one_polyline_per_path() {
    let g = small_grid();
    let f = two_path_figure(&g);
    let svg = render_svg(&f, &RenderOptions::default());
    let doc = parse(&svg);
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let polylines: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .collect();
    assert_eq!(polylines.len(), 2);
    assert_eq!(polylines[1].attribute("stroke-dasharray"), Some("8 5"));
    assert_eq!(polylines[0].attribute("stroke-dasharray"), None);
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::to_owned))
        .collect();
    for label in [
        "traditional A*",
        "improved A*",
        "start",
        "goal",
        "local goal 1",
        "two paths",
        "1 m",
    ] {
        assert!(texts.iter().any(|t| t == label), "missing text {label:?}");
    }
    // The map is 4 m wide: the scale bar is a round length near 1/5 of it.
    let scale = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("scale-label"))
        .unwrap();
    assert_eq!(scale.text(), Some("1 m"));
    // Two key nodes, both in the first path's colour.
    let keys: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("key-node"))
        .collect();
    assert_eq!(keys.len(), 2);
    assert_eq!(keys[0].attribute("stroke"), Some(PALETTE[0].hex().as_str()));
}

#[test]
fn output_is_deterministic() {
    let g = small_grid();
    let f = two_path_figure(&g);
    let o = RenderOptions::default();
    assert_eq!(render_svg(&f, &o), render_svg(&f, &o));
    assert_eq!(render_png(&f, &o).unwrap(), render_png(&f, &o).unwrap());
    let panels = [f.clone(), f.clone()];
    assert_eq!(
        render_panels_svg(&panels, 2, &o),
        render_panels_svg(&panels, 2, &o)
    );
}

#[test]
fn world_points_map_to_pixels_with_y_flipped() {
    let g = small_grid();
    let mut f = PlanFigure::new(&g);
    // Centre of cell (2, 17): world (0.5, 3.5).
    let start = g.world_from_cell(Cell::new(2, 17));
    f.start = Some(start);
    let o = RenderOptions::default();
    assert_eq!(auto_pixels_per_cell(&g), 40.0);
    // No title: the map's top-left corner is at the 12 px margin; 40 px per cell = 200 px per m.
    let (x, y) = pixel_from_world(&f, &o, start).unwrap();
    assert_eq!((x, y), (12.0 + 0.5 * 200.0, 12.0 + 800.0 - 3.5 * 200.0));
    // Near the top of the world is near the top of the image.
    let (_, y_top) = pixel_from_world(&f, &o, p(1.0, 3.9)).unwrap();
    let (_, y_bottom) = pixel_from_world(&f, &o, p(1.0, 0.1)).unwrap();
    assert!(y_top < y_bottom);
    assert_eq!(y_bottom - y_top, 3.8 * 200.0);
    // The map corners.
    assert_eq!(pixel_from_world(&f, &o, p(0.0, 4.0)), Some((12.0, 12.0)));
    assert_eq!(pixel_from_world(&f, &o, p(4.0, 0.0)), Some((812.0, 812.0)));
    assert_eq!(pixel_from_world(&f, &o, p(f64::NAN, 0.0)), None);

    let svg = render_svg(&f, &o);
    let doc = parse(&svg);
    let circle = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("start"))
        .unwrap();
    assert_eq!((attr(circle, "cx"), attr(circle, "cy")), (x, y));

    // With an offset origin the same cell lands on the same pixel.
    let g2 = OccupancyGrid::new(20, 20, 0.2, p(-3.0, 7.0)).unwrap();
    let f2 = PlanFigure::new(&g2);
    let start2 = g2.world_from_cell(Cell::new(2, 17));
    assert_eq!(pixel_from_world(&f2, &o, start2), Some((x, y)));
}

#[test]
fn png_has_the_svg_size_and_the_right_colours() {
    let g = small_grid();
    let f = two_path_figure(&g);
    let o = RenderOptions::default();
    let svg = render_svg(&f, &o);
    let doc = parse(&svg);
    let root = doc.root_element();
    let img = decode(&render_png(&f, &o).unwrap());
    assert_eq!(f64::from(img.width()), attr(root, "width"));
    assert_eq!(f64::from(img.height()), attr(root, "height"));

    let centre = |x, y| pixel_from_world(&f, &o, g.world_from_cell(Cell::new(x, y))).unwrap();
    // Occupied cell centre: dark.
    let occ = pixel(&img, centre(5, 5));
    assert!(occ[0] < 60 && occ[1] < 60 && occ[2] < 60, "{occ:?}");
    // Free cell far from paths: white.
    assert_eq!(pixel(&img, centre(15, 15)), [255, 255, 255, 255]);
    assert_eq!(pixel(&img, centre(12, 3)), [255, 255, 255, 255]);
    // Unknown: mid grey.
    let unk = pixel(&img, centre(10, 19));
    assert!(unk[0] > 100 && unk[0] < 200 && unk[0] == unk[1] && unk[1] == unk[2]);
    // On the first path (horizontal leg along row 10): the path's colour.
    let on_path = pixel(&img, centre(8, 10));
    assert!(close(on_path, PALETTE[0], 40), "{on_path:?}");
    // The start disc is green-ish, the goal star red-ish.
    let s = pixel(&img, pixel_from_world(&f, &o, p(0.3, 0.3)).unwrap());
    assert!(s[1] > 120 && s[0] < 100 && s[2] < 100, "{s:?}");
    let gl = pixel(&img, pixel_from_world(&f, &o, p(3.7, 3.5)).unwrap());
    assert!(gl[0] > 150 && gl[1] < 80 && gl[2] < 80, "{gl:?}");
}

#[test]
fn explicit_colours_and_palette_order() {
    let g = small_grid();
    let mut f = PlanFigure::new(&g);
    let line = vec![p(0.5, 3.1), p(3.5, 3.1)];
    let mut red = FigurePath::new("red", line.clone());
    red.colour = Some(Rgb(200, 0, 0));
    f.paths = vec![
        red,
        FigurePath::new("first", line.clone()),
        FigurePath::new("second", line),
    ];
    let svg = render_svg(&f, &RenderOptions::default());
    let doc = parse(&svg);
    let strokes: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| n.attribute("stroke").unwrap().to_owned())
        .collect();
    assert_eq!(strokes, ["#c80000", &PALETTE[0].hex(), &PALETTE[1].hex()]);
}

#[test]
fn degenerate_input_never_panics() {
    let g = small_grid();
    let mut f = PlanFigure::new(&g);
    f.title = Some("<&> \"quotes\" 'apos' \u{0} tab\t é ünïcode 中文".into());
    f.start = Some(p(f64::NAN, 1.0));
    f.goal = Some(p(1e300, -1e300));
    f.paths = vec![
        FigurePath::new("empty", vec![]),
        FigurePath::new("one point", vec![p(1.0, 1.0)]),
        FigurePath::new(
            "with NaN & inf",
            vec![
                p(0.5, 0.5),
                p(f64::NAN, 2.0),
                p(2.0, f64::INFINITY),
                p(3.5, 0.5),
                p(1e308, 1e308),
            ],
        ),
        FigurePath::new("", vec![p(-100.0, -100.0), p(100.0, 100.0)]),
    ];
    f.paths[2].key_nodes = vec![p(f64::NAN, f64::NAN), p(0.5, 0.5)];
    f.markers = vec![
        FigureMarker::new("", p(1.0, 1.0)),
        FigureMarker::new("outside", p(-50.0, 2.0)),
    ];
    let o = RenderOptions::default();
    let svg = render_svg(&f, &o);
    let doc = parse(&svg);
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .count(),
        4
    );
    assert!(svg.contains("with NaN &amp; inf"));
    for n in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        for xy in n.attribute("points").unwrap().split_whitespace() {
            for v in xy.split(',') {
                assert!(v.parse::<f64>().unwrap().is_finite(), "{xy}");
            }
        }
    }
    let img = decode(&render_png(&f, &o).unwrap());
    // The NaN-skipping polyline still joins its finite points: its bottom leg is drawn.
    let on = pixel(&img, pixel_from_world(&f, &o, p(2.0, 0.5)).unwrap());
    assert!(close(on, PALETTE[2], 40), "{on:?}");

    // Odd options.
    for o in [
        RenderOptions {
            pixels_per_cell: Some(f64::NAN),
            ..RenderOptions::default()
        },
        RenderOptions {
            pixels_per_cell: Some(-3.0),
            grid_lines: Some(true),
            text_scale: Some(0),
            ..RenderOptions::default()
        },
        RenderOptions {
            text_scale: Some(u32::MAX),
            hide_legend: true,
            hide_scale_bar: true,
            ..RenderOptions::default()
        },
    ] {
        parse(&render_svg(&f, &o));
        decode(&render_png(&f, &o).unwrap());
    }
}

#[test]
fn one_cell_grid() {
    let mut g = OccupancyGrid::new(1, 1, 0.05, p(2.0, 3.0)).unwrap();
    let mut f = PlanFigure::new(&g);
    f.start = Some(p(2.025, 3.025));
    let o = RenderOptions::default();
    parse(&render_svg(&f, &o));
    let img = decode(&render_png(&f, &o).unwrap());
    assert!(img.width() >= 40 && img.height() >= 40);
    g.set(Cell::new(0, 0), CellState::Occupied).unwrap();
    let mut f = PlanFigure::new(&g);
    f.paths = vec![FigurePath::new("a very long label for a tiny map", vec![])];
    let svg = render_svg(&f, &o);
    parse(&svg);
    let img = decode(&render_png(&f, &o).unwrap());
    let c = pixel(&img, pixel_from_world(&f, &o, p(2.025, 3.025)).unwrap());
    assert!(c[0] < 60, "{c:?}");
}

#[test]
fn grid_lines_only_for_large_cells() {
    let g = small_grid();
    let f = PlanFigure::new(&g);
    let svg = render_svg(&f, &RenderOptions::default());
    assert!(svg.contains("grid-lines"));
    let coarse = RenderOptions {
        pixels_per_cell: Some(4.0),
        ..RenderOptions::default()
    };
    assert!(!render_svg(&f, &coarse).contains("grid-lines"));
    let forced = RenderOptions {
        grid_lines: Some(true),
        ..coarse
    };
    assert!(render_svg(&f, &forced).contains("grid-lines"));
}

#[test]
fn panels_side_by_side() {
    let g = small_grid();
    let f = two_path_figure(&g);
    let mut other = f.clone();
    other.title = Some("other".into());
    let o = RenderOptions::default();
    let single = decode(&render_png(&f, &o).unwrap());
    let figs = [f.clone(), other.clone(), f];
    let svg = render_panels_svg(&figs, 2, &o);
    let doc = parse(&svg);
    assert_eq!(
        doc.descendants()
            .filter(|n| n.attribute("class") == Some("figure"))
            .count(),
        3
    );
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .count(),
        6
    );
    // Clip-path ids are unique across panels.
    let ids: Vec<_> = doc
        .descendants()
        .filter_map(|n| n.attribute("id"))
        .collect();
    let mut unique = ids.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(ids.len(), unique.len());
    assert_eq!(ids.len(), 3);

    let img = decode(&render_panels_png(&figs, 2, &o).unwrap());
    assert_eq!(img.width(), 2 * single.width());
    assert_eq!(img.height(), 2 * single.height());
    // The second panel is offset by one panel width: its occupied cell is dark too.
    let (x, y) = pixel_from_world(&figs[1], &o, p(1.1, 1.1)).unwrap();
    let c = img.get_pixel(x as u32 + single.width(), y as u32).0;
    assert!(c[0] < 60, "{c:?}");

    assert_eq!(render_panels_png(&[], 2, &o), Err(RenderError::NoFigures));
    parse(&render_panels_svg(&[], 0, &o));
    decode(&render_panels_png(&figs, 0, &o).unwrap());
}

/// A deterministic pseudo-random grid with about `percent`% occupied cells.
fn noisy_grid(w: usize, h: usize, percent: u64) -> OccupancyGrid {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let cells = (0..w * h)
        .map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            if (state >> 33) % 100 < percent {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
        .collect();
    OccupancyGrid::from_cells(w, h, 0.05, p(0.0, 0.0), cells).unwrap()
}

#[test]
fn large_grids_render_compactly() {
    // Building-like: walls every 50 cells with doors, shelves; 1006 x 1674 like the warehouse map.
    let (w, h) = (1006, 1674);
    let mut g = OccupancyGrid::new(w, h, 0.05, p(0.0, 0.0)).unwrap();
    for y in 0..h {
        for x in 0..w {
            let wall = (x % 50 == 0 && y % 200 > 20) || (y % 100 == 0 && x % 80 > 10);
            let shelf = x % 50 > 10 && x % 50 < 14 && y % 100 > 20 && y % 100 < 80;
            if wall || shelf || x == w - 1 || y == h - 1 {
                g.set(Cell::new(x, y), CellState::Occupied).unwrap();
            }
        }
    }
    let mut f = PlanFigure::new(&g);
    f.paths = vec![FigurePath::new(
        "path",
        vec![p(1.0, 1.0), p(40.0, 1.0), p(40.0, 80.0)],
    )];
    let o = RenderOptions::default();
    let svg = render_svg(&f, &o);
    assert!(svg.len() < 3_000_000, "SVG is {} bytes", svg.len());
    assert!(!svg.contains("<image"), "structured maps stay vector");
    parse(&svg);
    let img = decode(&render_png(&f, &o).unwrap());
    assert_eq!(img.width() as usize, 2 * w + 24);

    // Noise cannot be merged: the SVG embeds the grid as an image and stays small.
    let t = Instant::now();
    let g = noisy_grid(2000, 2000, 20);
    let mut f = PlanFigure::new(&g);
    f.paths = vec![FigurePath::new(
        "diagonal",
        vec![p(0.0, 0.0), p(100.0, 100.0)],
    )];
    let svg = render_svg(&f, &o);
    let t_svg = t.elapsed();
    assert!(svg.contains("<image"));
    assert!(svg.len() < 5_000_000, "SVG is {} bytes", svg.len());
    parse(&svg);
    let t = Instant::now();
    let png = render_png(&f, &o).unwrap();
    let t_png = t.elapsed();
    let img = decode(&png);
    assert_eq!(img.width(), 4000 + 24);
    // Timing is reported, not asserted (speed targets live in benchmarks).
    println!(
        "2000 x 2000 noisy grid: SVG {} bytes in {t_svg:?}, PNG {} bytes in {t_png:?}",
        svg.len(),
        png.len()
    );

    // Too large a scale is refused for PNG, not attempted; SVG still works.
    let huge = RenderOptions {
        pixels_per_cell: Some(40.0),
        grid_lines: Some(false),
        ..RenderOptions::default()
    };
    assert!(matches!(
        render_png(&f, &huge),
        Err(RenderError::ImageTooLarge { .. })
    ));
    assert!(render_svg(&PlanFigure::new(&noisy_grid(200, 200, 0)), &huge).len() < 10_000);
}
