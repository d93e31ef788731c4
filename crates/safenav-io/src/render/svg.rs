//! SVG output, written by hand: deterministic (fixed decimals, fixed element order), one
//! `<polyline>` per path, real `<text>` laid out with the bitmap font's metrics.
//!
//! The grid is drawn as vector rectangles: each row's runs of equal non-free cells, merged with
//! identical runs of the rows below into one rectangle, as one `<path>` per cell state in cell
//! units. A map so detailed that this would need more than [`SVG_MAX_CELL_RECTS`] rectangles is
//! embedded instead as a base64 PNG `<image>` at one pixel per cell (drawn pixelated), so the file
//! stays small: the 1006 x 1674 cell ROS warehouse map is 70 kB of vector cells, a 2000 x 2000
//! grid of random noise about 1 MB as an image. (Browsers honour the pixelated hint; librsvg 2.54
//! smooths the embedded image when scaling it.)

use std::fmt::Write as _;

use safenav::{CellState, OccupancyGrid};

use super::figure::{PlanFigure, Rgb};
use super::font;
use super::layout::{self, Layout, Shape, Swatch, Text, panel_offsets};
use super::overlay::{self, ObstacleMark, Overlay};
use super::raster::grid_png;
use super::style::{
    self, FREE, GRID_LINE, INK, KEY_NODE_RADIUS, KEY_NODE_WIDTH, LEGEND_FRAME, OCCUPIED,
    OUTLINE_WIDTH, PATH_WIDTH, RenderOptions, START_RADIUS, UNKNOWN, UNMAPPED_COLOUR,
};

/// Above this many merged cell rectangles the SVG embeds the grid as a PNG image.
pub const SVG_MAX_CELL_RECTS: usize = 40_000;

/// Font stack of SVG text (monospace, matching the bitmap font's fixed advance).
const FONT_FAMILY: &str = "DejaVu Sans Mono, Menlo, Consolas, monospace";

/// Renders `figure` as a standalone SVG document.
///
/// Deterministic: the same figure and options give byte-identical output. Never fails: points
/// that are not finite are skipped, drawing is clipped to the map.
pub fn render_svg(figure: &PlanFigure<'_>, options: &RenderOptions) -> String {
    let layout = Layout::new(figure, options);
    render_layout(figure, &layout, &Overlay::default())
}

/// A standalone SVG document of `figure` laid out as `layout`, with `overlay`'s layers.
pub(crate) fn render_layout(
    figure: &PlanFigure<'_>,
    layout: &Layout,
    overlay: &Overlay<'_>,
) -> String {
    let mut out = String::new();
    header(&mut out, layout.width, layout.height);
    write_figure(&mut out, figure, layout, overlay, "p0-");
    out.push_str("</svg>\n");
    out
}

/// Renders several figures side by side as one SVG document, `columns` panels per row (0 counts
/// as 1), in the order given; every panel cell is as large as the largest panel. No figures give
/// an empty 1 x 1 document.
pub fn render_panels_svg(
    figures: &[PlanFigure<'_>],
    columns: usize,
    options: &RenderOptions,
) -> String {
    let layouts: Vec<Layout> = figures.iter().map(|f| Layout::new(f, options)).collect();
    let (offsets, width, height) = panel_offsets(&layouts, columns);
    let mut out = String::new();
    header(&mut out, width.max(1.0), height.max(1.0));
    for (i, ((figure, layout), (dx, dy))) in figures.iter().zip(&layouts).zip(offsets).enumerate() {
        let _ = writeln!(out, r#"<g transform="translate({} {})">"#, num(dx), num(dy));
        write_figure(
            &mut out,
            figure,
            layout,
            &Overlay::default(),
            &format!("p{i}-"),
        );
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

pub(crate) fn header(out: &mut String, width: f64, height: f64) {
    let (w, h) = (num(width), num(height));
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" version="1.1" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="{FONT_FAMILY}">"#
    );
    let _ = writeln!(
        out,
        r#"<rect width="{w}" height="{h}" fill="{}"/>"#,
        FREE.hex()
    );
}

/// Writes one figure's elements, with `overlay`'s layers (all ids prefixed with `id`).
fn write_figure(
    out: &mut String,
    figure: &PlanFigure<'_>,
    layout: &Layout,
    overlay: &Overlay<'_>,
    id: &str,
) {
    let m = layout.map;
    let s = layout.text_scale;
    out.push_str("<g class=\"figure\">\n");
    if let Some(title) = &layout.title {
        let _ = writeln!(out, "<title>{}</title>", escape(&title.text));
    }
    let _ = writeln!(
        out,
        r#"<defs><clipPath id="{id}map"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath></defs>"#,
        num(m.x),
        num(m.y),
        num(m.w),
        num(m.h)
    );

    // The map: free background, then the other cells.
    let _ = writeln!(
        out,
        r#"<rect class="free" x="{}" y="{}" width="{}" height="{}" fill="{}"/>"#,
        num(m.x),
        num(m.y),
        num(m.w),
        num(m.h),
        FREE.hex()
    );
    write_grid(out, figure.grid, overlay.truth, layout);
    if layout.grid_lines {
        let mut d = String::new();
        for i in 1..figure.grid.width() {
            let x = (m.x + i as f64 * layout.ppc).floor() + 0.5;
            let _ = write!(d, "M{} {}V{}", num(x), num(m.y), num(m.y + m.h));
        }
        for j in 1..figure.grid.height() {
            let y = (m.y + j as f64 * layout.ppc).floor() + 0.5;
            let _ = write!(d, "M{} {}H{}", num(m.x), num(y), num(m.x + m.w));
        }
        if !d.is_empty() {
            let _ = writeln!(
                out,
                r#"<path class="grid-lines" d="{d}" fill="none" stroke="{}" stroke-width="1" shape-rendering="crispEdges"/>"#,
                GRID_LINE.hex()
            );
        }
    }
    let _ = writeln!(
        out,
        r#"<rect class="frame" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{}" stroke-width="1"/>"#,
        num(m.x - 0.5),
        num(m.y - 0.5),
        num(m.w + 1.0),
        num(m.h + 1.0),
        INK.hex()
    );

    // Sweeps, paths, obstacles and marks, clipped to the map.
    let _ = writeln!(out, r#"<g clip-path="url(#{id}map)">"#);
    for sweep in &overlay.sweeps {
        let mut points = sweep.points.clone();
        if points.len() == 1 {
            points.push(points[0]);
        }
        let (cap, join) = if sweep.square {
            ("square", "miter")
        } else {
            ("round", "round")
        };
        let _ = writeln!(
            out,
            r#"<polyline class="sweep" points="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linecap="{cap}" stroke-linejoin="{join}"/>"#,
            points_attr(&points),
            style::SWEEP_COLOUR.hex(),
            num(sweep.width)
        );
    }
    for (i, path) in figure.paths.iter().enumerate() {
        let colour = layout.path_colours.get(i).copied().unwrap_or(INK);
        let width = layout.path_widths.get(i).copied().unwrap_or(PATH_WIDTH);
        let mut points = layout.polyline(&path.points);
        if points.len() == 1 {
            // A zero-length segment: round caps draw it as a dot.
            points.push(points[0]);
        }
        let _ = writeln!(
            out,
            r#"<polyline class="path" points="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round"{}><title>{}</title></polyline>"#,
            points_attr(&points),
            colour.hex(),
            num(width),
            dash_attr(path.dashed),
            escape(&layout::clean_text(&path.label))
        );
        for (x, y) in layout.polyline(&path.key_nodes) {
            let _ = writeln!(
                out,
                r#"<circle class="key-node" cx="{}" cy="{}" r="{}" fill="none" stroke="{}" stroke-width="{}"/>"#,
                num(x),
                num(y),
                num(KEY_NODE_RADIUS),
                colour.hex(),
                num(KEY_NODE_WIDTH)
            );
        }
    }
    for o in &overlay.obstacles {
        write_obstacle(out, o);
    }
    for mark in &layout.marks {
        let class = match mark.shape {
            Shape::Disc => "start",
            Shape::Star => "goal",
            Shape::Diamond => "marker",
            Shape::Cross => "collision",
        };
        write_mark(out, mark.shape, mark.x, mark.y, mark.colour, Some(class));
    }
    out.push_str("</g>\n");
    for label in layout.marks.iter().filter_map(|m| m.label.as_ref()) {
        write_text(out, label, s, "label", true);
    }

    if let Some(title) = &layout.title {
        write_text(out, title, s, "title", false);
    }
    if let Some(bar) = &layout.scale_bar {
        let (x0, x1, y) = (bar.x, bar.x + bar.length_px.round(), bar.y.floor());
        let _ = writeln!(
            out,
            r#"<path class="scale-bar" d="M{} {}V{}M{} {}H{}M{} {}V{}" fill="none" stroke="{}" stroke-width="2"/>"#,
            num(x0 + 1.0),
            num(y - 4.0),
            num(y + 4.0),
            num(x0),
            num(y),
            num(x1),
            num(x1 - 1.0),
            num(y - 4.0),
            num(y + 4.0),
            INK.hex()
        );
        write_text(out, &bar.label, s, "scale-label", false);
    }
    if let Some(legend) = &layout.legend {
        let f = legend.frame;
        let _ = writeln!(
            out,
            r#"<g class="legend"><rect x="{}" y="{}" width="{}" height="{}" fill="{}" stroke="{}" stroke-width="1"/>"#,
            num(f.x + 0.5),
            num(f.y + 0.5),
            num(f.w - 1.0),
            num(f.h - 1.0),
            FREE.hex(),
            LEGEND_FRAME.hex()
        );
        for e in &legend.entries {
            let cx = (e.x0 + e.x1) / 2.0;
            match e.swatch {
                Swatch::Line {
                    dashed,
                    key_nodes,
                    width,
                } => {
                    let _ = writeln!(
                        out,
                        r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{}" stroke-linecap="{}"{}/>"#,
                        num(e.x0),
                        num(e.y),
                        num(e.x1),
                        num(e.y),
                        e.colour.hex(),
                        num(width),
                        if dashed { "butt" } else { "round" },
                        dash_attr(dashed)
                    );
                    if key_nodes {
                        let _ = writeln!(
                            out,
                            r#"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="{}" stroke-width="{}"/>"#,
                            num(cx),
                            num(e.y),
                            num(KEY_NODE_RADIUS),
                            e.colour.hex(),
                            num(KEY_NODE_WIDTH)
                        );
                    }
                }
                Swatch::Patch => {
                    let side = layout::patch_side(s);
                    let _ = writeln!(
                        out,
                        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{}"/>"#,
                        num((cx - side / 2.0).round()),
                        num((e.y - side / 2.0).round()),
                        num(side),
                        num(side),
                        e.colour.hex()
                    );
                }
                Swatch::Mark(shape) => write_mark(out, shape, cx, e.y, e.colour, None),
                Swatch::Ring => {
                    let _ = writeln!(
                        out,
                        r#"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="{}" stroke-width="{}"/>"#,
                        num(cx),
                        num(e.y),
                        num(style::LEGEND_RING_RADIUS),
                        e.colour.hex(),
                        num(style::RING_WIDTH)
                    );
                }
            }
            write_text(out, &e.label, s, "legend-label", false);
        }
        out.push_str("</g>\n");
    }
    out.push_str("</g>\n");
}

/// What a cell rectangle is drawn as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CellKind {
    /// Not drawn (the free background).
    Free,
    Occupied,
    Unknown,
    /// Free on the map, blocked in the truth.
    Unmapped,
}

impl From<CellState> for CellKind {
    fn from(s: CellState) -> Self {
        match s {
            CellState::Free => CellKind::Free,
            CellState::Occupied => CellKind::Occupied,
            CellState::Unknown => CellKind::Unknown,
        }
    }
}

/// One rectangle of equal cells: columns `x..x + w`, image rows `top..top + h` (row 0 at the top).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct CellRect {
    x: usize,
    top: usize,
    w: usize,
    h: usize,
    state: CellKind,
}

/// The non-free cells as rectangles: runs of equal cells in each row, merged downwards with
/// identical runs (same columns and state) of the next rows. Deterministic order.
fn cell_rects(grid: &OccupancyGrid) -> Vec<CellRect> {
    rects_by(grid.width(), grid.height(), |x, y| {
        overlay::state_at(grid, x, y).map_or(CellKind::Unknown, CellKind::from)
    })
}

/// The cells free on `grid` but blocked in `truth`, as rectangles like [`cell_rects`].
fn unmapped_rects(grid: &OccupancyGrid, truth: &OccupancyGrid) -> Vec<CellRect> {
    rects_by(grid.width(), grid.height(), |x, y| {
        if overlay::is_unmapped(
            overlay::state_at(grid, x, y),
            overlay::state_at(truth, x, y),
        ) {
            CellKind::Unmapped
        } else {
            CellKind::Free
        }
    })
}

/// Rectangles of the `w` x `h` cells whose kind (by cell (x, y), row 0 at the bottom) is not
/// free, merged as [`cell_rects`] says.
fn rects_by(w: usize, h: usize, kind: impl Fn(usize, usize) -> CellKind) -> Vec<CellRect> {
    let mut done = Vec::new();
    let mut open: Vec<CellRect> = Vec::new();
    for top in 0..h {
        let y = h - 1 - top;
        let mut next_open = Vec::with_capacity(open.len());
        let mut j = 0;
        let mut x = 0;
        while x < w {
            let state = kind(x, y);
            let start = x;
            while x < w && kind(x, y) == state {
                x += 1;
            }
            if state == CellKind::Free {
                continue;
            }
            let run_w = x - start;
            while let Some(r) = open.get(j).filter(|r| r.x < start) {
                done.push(*r);
                j += 1;
            }
            match open.get(j) {
                Some(r) if r.x == start && r.w == run_w && r.state == state => {
                    next_open.push(CellRect { h: r.h + 1, ..*r });
                    j += 1;
                }
                _ => next_open.push(CellRect {
                    x: start,
                    top,
                    w: run_w,
                    h: 1,
                    state,
                }),
            }
        }
        done.extend(open.get(j..).unwrap_or(&[]));
        open = next_open;
    }
    done.extend(open);
    done
}

/// Writes the grid's occupied and unknown cells (free cells are the background), and the cells
/// free on it but blocked in `truth` as unmapped.
fn write_grid(
    out: &mut String,
    grid: &OccupancyGrid,
    truth: Option<&OccupancyGrid>,
    layout: &Layout,
) {
    let m = layout.map;
    let mut rects = cell_rects(grid);
    let unmapped = truth.map_or_else(Vec::new, |t| unmapped_rects(grid, t));
    if rects.len() + unmapped.len() > SVG_MAX_CELL_RECTS
        && let Ok(png) = grid_png(grid, truth)
    {
        let _ = writeln!(
            out,
            r#"<image class="grid" x="{}" y="{}" width="{}" height="{}" preserveAspectRatio="none" image-rendering="optimizeSpeed" style="image-rendering:pixelated" xlink:href="data:image/png;base64,{}"/>"#,
            num(m.x),
            num(m.y),
            num(m.w),
            num(m.h),
            base64(&png)
        );
        return;
    }
    rects.extend(unmapped);
    if rects.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        r#"<g class="grid" transform="translate({} {}) scale({})" shape-rendering="crispEdges">"#,
        num(m.x),
        num(m.y),
        num_precise(layout.ppc)
    );
    for (kind, colour, class) in [
        (CellKind::Occupied, OCCUPIED, "occupied"),
        (CellKind::Unknown, UNKNOWN, "unknown"),
        (CellKind::Unmapped, UNMAPPED_COLOUR, "unmapped"),
    ] {
        let mut d = String::new();
        for r in rects.iter().filter(|r| r.state == kind) {
            let _ = write!(d, "M{} {}h{}v{}h-{}z", r.x, r.top, r.w, r.h, r.w);
        }
        if !d.is_empty() {
            let _ = writeln!(
                out,
                r#"<path class="{class}" fill="{}" d="{d}"/>"#,
                colour.hex()
            );
        }
    }
    out.push_str("</g>\n");
}

/// A filled, ink-outlined point mark of `shape` centred at (`x`, `y`).
fn write_mark(out: &mut String, shape: Shape, x: f64, y: f64, colour: Rgb, class: Option<&str>) {
    let class = class.map_or_else(String::new, |c| format!(r#" class="{c}""#));
    let style = format!(
        r#"fill="{}" stroke="{}" stroke-width="{}""#,
        colour.hex(),
        INK.hex(),
        num(OUTLINE_WIDTH)
    );
    let _ = match shape {
        Shape::Disc => writeln!(
            out,
            r#"<circle{class} cx="{}" cy="{}" r="{}" {style}/>"#,
            num(x),
            num(y),
            num(START_RADIUS)
        ),
        Shape::Star => writeln!(
            out,
            r#"<polygon{class} points="{}" {style}/>"#,
            points_attr(&layout::star(x, y))
        ),
        Shape::Diamond => writeln!(
            out,
            r#"<polygon{class} points="{}" {style}/>"#,
            points_attr(&layout::diamond(x, y))
        ),
        Shape::Cross => writeln!(
            out,
            r#"<polygon{class} points="{}" {style}/>"#,
            points_attr(&layout::cross(x, y))
        ),
    };
}

/// A moving obstacle: a red square or disc of its true size.
fn write_obstacle(out: &mut String, o: &ObstacleMark) {
    let fill = style::OBSTACLE_COLOUR.hex();
    let _ = if o.square {
        writeln!(
            out,
            r#"<rect class="moving-obstacle" x="{}" y="{}" width="{}" height="{}" fill="{fill}"/>"#,
            num(o.x - o.half),
            num(o.y - o.half),
            num(2.0 * o.half),
            num(2.0 * o.half)
        )
    } else {
        writeln!(
            out,
            r#"<circle class="moving-obstacle" cx="{}" cy="{}" r="{}" fill="{fill}"/>"#,
            num(o.x),
            num(o.y),
            num(o.half)
        )
    };
}

fn write_text(out: &mut String, text: &Text, scale: u32, class: &str, halo: bool) {
    // The font's 5 x 7 cell at `scale` matches a monospace font of 10 * scale px (0.6 em advance).
    let size = 10 * scale;
    let baseline = text.y + f64::from(font::HEIGHT * scale);
    let halo = if halo {
        r##" stroke="#ffffff" stroke-width="3" stroke-linejoin="round" paint-order="stroke""##
    } else {
        ""
    };
    let weight = if class == "title" {
        r#" font-weight="bold""#
    } else {
        ""
    };
    let _ = writeln!(
        out,
        r#"<text class="{class}" x="{}" y="{}" font-size="{size}" fill="{}"{weight}{halo} xml:space="preserve">{}</text>"#,
        num(text.x),
        num(baseline),
        INK.hex(),
        escape(&text.text)
    );
}

fn dash_attr(dashed: bool) -> String {
    if dashed {
        format!(
            r#" stroke-dasharray="{} {}""#,
            num(style::DASH[0]),
            num(style::DASH[1])
        )
    } else {
        String::new()
    }
}

fn points_attr(points: &[(f64, f64)]) -> String {
    let v: Vec<String> = points
        .iter()
        .map(|&(x, y)| format!("{},{}", num(x), num(y)))
        .collect();
    v.join(" ")
}

/// A coordinate with at most two decimals, trailing zeros dropped ("12", "12.5", "-0.25").
pub(crate) fn num(v: f64) -> String {
    fixed(v, 2)
}

/// A scale factor with at most six decimals.
fn num_precise(v: f64) -> String {
    fixed(v, 6)
}

fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "0".to_owned();
    }
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Escapes text for XML content and attribute values.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Standard base64 with padding.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk.first().copied().unwrap_or(0),
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (i, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if i <= chunk.len() {
                out.push(char::from(ALPHABET[(n >> shift) as usize & 63]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use safenav::{Cell, Point2};

    #[test]
    fn numbers_are_short_and_stable() {
        assert_eq!(num(12.0), "12");
        assert_eq!(num(12.5), "12.5");
        assert_eq!(num(0.126), "0.13");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(f64::NAN), "0");
        assert_eq!(num_precise(2.0833333333), "2.083333");
    }

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected);
        }
    }

    #[test]
    fn escape_covers_markup() {
        assert_eq!(
            escape(r#"<a & "b">'"#),
            "&lt;a &amp; &quot;b&quot;&gt;&apos;"
        );
    }

    #[test]
    fn cell_rects_merge_runs_and_rows() {
        // A 2 x 2 block and a single unknown cell on a 5 x 4 grid.
        let mut g = OccupancyGrid::new(5, 4, 1.0, Point2::default()).unwrap();
        for (x, y) in [(1, 1), (2, 1), (1, 2), (2, 2)] {
            g.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
        g.set(Cell::new(4, 0), CellState::Unknown).unwrap();
        let rects = cell_rects(&g);
        assert_eq!(rects.len(), 2);
        assert!(rects.contains(&CellRect {
            x: 1,
            top: 1,
            w: 2,
            h: 2,
            state: CellKind::Occupied
        }));
        assert!(rects.contains(&CellRect {
            x: 4,
            top: 3,
            w: 1,
            h: 1,
            state: CellKind::Unknown
        }));
        // Every non-free cell is covered exactly once.
        let covered: usize = rects.iter().map(|r| r.w * r.h).sum();
        assert_eq!(covered, 5);
    }
}
