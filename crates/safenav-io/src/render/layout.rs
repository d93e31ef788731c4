//! Where everything goes: the pixel layout of one figure, shared by the SVG and PNG writers so both
//! draw the same picture, and the world -> pixel transform.
//!
//! From top to bottom: margin, title, map, a footer with the scale bar (left) and the legend box
//! (right), margin. The map is `width x height` cells of `pixels_per_cell` px; world y up becomes
//! image y down.

use safenav::{OccupancyGrid, Point2};

use super::figure::{FigurePath, PlanFigure, Rgb};
use super::font;
use super::style::{
    self, AUTO_GRID_LINES_MIN_PX, GOAL, MARKER_COLOUR, PALETTE, PATH_WIDTH, RenderOptions, START,
};

/// Space around the figure (px).
const MARGIN: f64 = 12.0;
/// Space between title and map, and between map and footer (px).
const GAP: f64 = 10.0;
/// Padding inside the legend box (px).
const LEGEND_PAD: f64 = 6.0;
/// Length of a legend swatch line (px).
const SWATCH: f64 = 28.0;
/// Space between swatch and label, and between legend rows (px).
const LEGEND_SPACING: f64 = 6.0;
/// Space between the scale bar and the legend box (px).
const FOOTER_SPACING: f64 = 24.0;
/// Height of the scale bar's end ticks (px); the label sits below them.
const SCALE_TICK: f64 = 8.0;
/// Distance from a point mark to its label (px).
const LABEL_OFFSET: f64 = 9.0;
/// Pixel coordinates are clamped to +-this, so absurd world points stay finite and printable.
const COORD_LIMIT: f64 = 1.0e6;
/// Grid lines are drawn only up to this many cells per side (more would be a grey blur anyway).
const MAX_GRID_LINES: usize = 4096;

/// An axis-aligned rectangle in pixels (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PxRect {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

impl PxRect {
    fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x && x <= self.x + self.w && y >= self.y && y <= self.y + self.h
    }
}

/// A line of text placed with its top-left corner at (`x`, `y`) (whole pixels).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Text {
    pub x: f64,
    pub y: f64,
    pub text: String,
}

/// The scale bar: a horizontal bar from `x` to `x + length_px` at height `y`, with end ticks.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ScaleBar {
    pub x: f64,
    pub y: f64,
    pub length_px: f64,
    pub label: Text,
}

/// What a legend row shows before its label.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Swatch {
    /// A line of `width` px (a path), dashed or solid, with a key-node circle on it or not.
    Line {
        dashed: bool,
        key_nodes: bool,
        width: f64,
    },
    /// A filled square (a kind of cell or obstacle).
    Patch,
    /// A point mark of this shape (outlined like the marks on the map).
    Mark(Shape),
    /// A hollow circle `RING_RADIUS` px in radius (the animation's local goal).
    Ring,
}

/// One legend row: a swatch from `x0` to `x1` centred at height `y`, then the label.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    pub x0: f64,
    pub x1: f64,
    pub y: f64,
    pub colour: Rgb,
    pub swatch: Swatch,
    pub label: Text,
}

/// A legend row to add after the paths' rows.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendItem {
    pub label: String,
    pub colour: Rgb,
    pub swatch: Swatch,
}

/// A point mark to add after the figure's markers, start and goal.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MarkSpec {
    pub shape: Shape,
    pub at: Point2,
    pub colour: Rgb,
    pub label: String,
}

/// What a figure needs beyond a [`PlanFigure`] (run figures, animation frames).
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct LayoutExtras {
    /// Stroke width of each path (px), by index; paths without an entry get `PATH_WIDTH`.
    pub path_widths: Vec<f64>,
    /// Legend rows after the paths' rows.
    pub legend: Vec<LegendItem>,
    /// Reserve a line of text under the map, at least as wide as this text (the animation's
    /// caption).
    pub caption: Option<String>,
    /// Point marks drawn after the markers, start and goal.
    pub marks: Vec<MarkSpec>,
}

/// The legend: a box with one row per path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Legend {
    pub frame: PxRect,
    pub entries: Vec<LegendEntry>,
}

/// The symbol of a point mark.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    /// Filled disc.
    Disc,
    /// Filled five-pointed star.
    Star,
    /// Filled diamond.
    Diamond,
    /// Filled diagonal cross (a collision site).
    Cross,
}

/// A start, goal or marker, at pixel (`x`, `y`), with its label (if inside the map).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PointMark {
    pub shape: Shape,
    pub x: f64,
    pub y: f64,
    pub colour: Rgb,
    pub label: Option<Text>,
}

/// The resolved layout of one figure.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    /// Figure size (whole px).
    pub width: f64,
    pub height: f64,
    /// Pixels per cell, and pixels per metre.
    pub ppc: f64,
    pub ppm: f64,
    /// The map's rectangle (its top-left corner on whole pixels).
    pub map: PxRect,
    origin: Point2,
    /// Text scale (multiple of the 5 x 7 font).
    pub text_scale: u32,
    pub grid_lines: bool,
    pub title: Option<Text>,
    pub scale_bar: Option<ScaleBar>,
    pub legend: Option<Legend>,
    /// The colour of each path, in order.
    pub path_colours: Vec<Rgb>,
    /// The stroke width of each path (px), in order.
    pub path_widths: Vec<f64>,
    /// The caption line under the map, if reserved (its text is the reserved sample).
    pub caption: Option<Text>,
    /// Start, goal and markers, in drawing order.
    pub marks: Vec<PointMark>,
}

/// Replaces characters that XML 1.0 cannot carry (and that the font cannot draw) by spaces.
pub(crate) fn clean_text(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() || c == '\u{fffe}' || c == '\u{ffff}' {
                ' '
            } else {
                c
            }
        })
        .collect()
}

/// A round scale-bar length close to a fifth of `width_m`: 1, 2 or 5 x 10^k m, with its label
/// ("1 m", "0.5 m", "20 m"). `None` for a width that is not finite and positive or absurd.
pub(crate) fn scale_bar_length(width_m: f64) -> Option<(f64, String)> {
    let target = width_m / 5.0;
    if !(target.is_finite() && target > 0.0) {
        return None;
    }
    let k = target.log10().floor();
    if !(-12.0..=15.0).contains(&k) {
        return None;
    }
    let k = k as i32;
    let (mut best, mut best_err) = ((1.0, k), f64::INFINITY);
    for (m, e) in [(1.0, k), (2.0, k), (5.0, k), (1.0, k + 1)] {
        let err = (m * 10f64.powi(e) / target).ln().abs();
        if err < best_err {
            best = (m, e);
            best_err = err;
        }
    }
    let (m, e) = best;
    let length = m * 10f64.powi(e);
    let decimals = (-e).max(0) as usize;
    Some((length, format!("{length:.decimals$} m")))
}

/// The colour of each path: its own, or the next colour of [`PALETTE`] in turn.
pub(crate) fn path_colours(paths: &[FigurePath]) -> Vec<Rgb> {
    let mut next = 0usize;
    paths
        .iter()
        .map(|p| {
            p.colour.unwrap_or_else(|| {
                let c = PALETTE[next % PALETTE.len()];
                next += 1;
                c
            })
        })
        .collect()
}

impl Layout {
    /// Lays out `figure` with `options`.
    pub(crate) fn new(figure: &PlanFigure<'_>, options: &RenderOptions) -> Self {
        Self::with_extras(figure, options, &LayoutExtras::default())
    }

    /// Lays out `figure` with `options` and `extras`.
    pub(crate) fn with_extras(
        figure: &PlanFigure<'_>,
        options: &RenderOptions,
        extras: &LayoutExtras,
    ) -> Self {
        let grid: &OccupancyGrid = figure.grid;
        let ppc = options.resolved_pixels_per_cell(grid);
        let ppm = ppc / grid.resolution_m();
        let map_w = grid.width() as f64 * ppc;
        let map_h = grid.height() as f64 * ppc;
        let s = options
            .text_scale
            .map_or((map_w / 400.0).round().clamp(1.0, 4.0) as u32, |t| {
                t.clamp(1, 8)
            });
        // Text blocks take the cap height plus the descenders.
        let cap_h = f64::from(font::HEIGHT * s);
        let line_h = f64::from((font::HEIGHT + font::DESCENT) * s);
        let grid_lines = options.grid_lines.unwrap_or(ppc >= AUTO_GRID_LINES_MIN_PX)
            && grid.width() <= MAX_GRID_LINES
            && grid.height() <= MAX_GRID_LINES;

        let title_text = figure.title.as_deref().map(clean_text);
        let title_w = title_text
            .as_deref()
            .map_or(0.0, |t| font::text_width(t, s));

        // Footer pieces, sized before they are placed.
        let scale = if options.hide_scale_bar {
            None
        } else {
            scale_bar_length(grid.width_m())
                .map(|(len_m, label)| (len_m * ppm, label))
                .filter(|(len_px, _)| len_px.is_finite() && *len_px >= 2.0)
        };
        let scale_w = scale
            .as_ref()
            .map_or(0.0, |(len, label)| len.max(font::text_width(label, s)));
        let scale_h = if scale.is_some() {
            SCALE_TICK + 4.0 + line_h
        } else {
            0.0
        };

        let path_colours = path_colours(&figure.paths);
        let path_widths: Vec<f64> = (0..figure.paths.len())
            .map(|i| {
                extras
                    .path_widths
                    .get(i)
                    .copied()
                    .filter(|w| w.is_finite() && *w > 0.0)
                    .unwrap_or(PATH_WIDTH)
            })
            .collect();
        let items: Vec<LegendItem> = figure
            .paths
            .iter()
            .zip(&path_colours)
            .zip(&path_widths)
            .map(|((path, &colour), &width)| LegendItem {
                label: path.label.clone(),
                colour,
                swatch: Swatch::Line {
                    dashed: path.dashed,
                    key_nodes: !path.key_nodes.is_empty(),
                    width,
                },
            })
            .chain(extras.legend.iter().cloned())
            .collect();
        let labels: Vec<String> = items.iter().map(|i| clean_text(&i.label)).collect();
        let show_legend = !options.hide_legend && !items.is_empty();
        let (legend_w, legend_h) = if show_legend {
            let text_w = labels
                .iter()
                .map(|l| font::text_width(l, s))
                .fold(0.0, f64::max);
            let n = labels.len() as f64;
            (
                (LEGEND_PAD * 2.0 + SWATCH + LEGEND_SPACING + text_w).ceil(),
                LEGEND_PAD * 2.0 + n * line_h + (n - 1.0) * LEGEND_SPACING,
            )
        } else {
            (0.0, 0.0)
        };
        let footer_w = match (scale.is_some(), show_legend) {
            (true, true) => scale_w + FOOTER_SPACING + legend_w,
            (true, false) => scale_w,
            (false, true) => legend_w,
            (false, false) => 0.0,
        };
        let footer_h = scale_h.max(legend_h);
        let caption_text = extras.caption.as_deref().map(clean_text);
        let caption_w = caption_text
            .as_deref()
            .map_or(0.0, |t| font::text_width(t, s));

        let content_w = map_w.max(footer_w).max(title_w).max(caption_w);
        let width = (2.0 * MARGIN + content_w).ceil();
        let map_x = MARGIN + ((content_w - map_w) / 2.0).floor();
        let map_y = if title_text.is_some() {
            MARGIN + line_h + GAP
        } else {
            MARGIN
        };
        let map = PxRect {
            x: map_x,
            y: map_y,
            w: map_w,
            h: map_h,
        };
        let title = title_text.map(|text| Text {
            x: (MARGIN + (content_w - title_w) / 2.0).round(),
            y: MARGIN,
            text,
        });

        let caption = caption_text.map(|text| Text {
            x: map_x
                .min(MARGIN + content_w - caption_w)
                .max(MARGIN)
                .round(),
            y: (map_y + map_h + GAP).ceil(),
            text,
        });
        let footer_y = match &caption {
            Some(c) => (c.y + line_h + GAP).ceil(),
            None => (map_y + map_h + GAP).ceil(),
        };
        let (fx0, fx1) = if footer_w <= map_w {
            (map_x, map_x + map_w)
        } else {
            (MARGIN, MARGIN + content_w)
        };
        let scale_bar = scale.map(|(len, label)| {
            let x = (fx0 + (scale_w - len) / 2.0).round();
            let lw = font::text_width(&label, s);
            ScaleBar {
                x,
                y: footer_y + SCALE_TICK / 2.0,
                length_px: len,
                label: Text {
                    x: (x + (len - lw) / 2.0).round(),
                    y: footer_y + SCALE_TICK + 4.0,
                    text: label,
                },
            }
        });
        let legend = show_legend.then(|| {
            let frame = PxRect {
                x: (fx1 - legend_w).floor(),
                y: footer_y,
                w: legend_w,
                h: legend_h,
            };
            let entries = labels
                .into_iter()
                .zip(&items)
                .enumerate()
                .map(|(i, (text, item))| {
                    let top = frame.y + LEGEND_PAD + i as f64 * (line_h + LEGEND_SPACING);
                    let x0 = frame.x + LEGEND_PAD;
                    LegendEntry {
                        x0,
                        x1: x0 + SWATCH,
                        y: top + (cap_h / 2.0).floor(),
                        colour: item.colour,
                        swatch: item.swatch,
                        label: Text {
                            x: x0 + SWATCH + LEGEND_SPACING,
                            y: top,
                            text,
                        },
                    }
                })
                .collect();
            Legend { frame, entries }
        });
        let height = if footer_h > 0.0 {
            footer_y + footer_h + MARGIN
        } else if let Some(c) = &caption {
            c.y + line_h + MARGIN
        } else {
            map_y + map_h + MARGIN
        }
        .ceil();

        let mut layout = Layout {
            width,
            height,
            ppc,
            ppm,
            map,
            origin: grid.origin(),
            text_scale: s,
            grid_lines,
            title,
            scale_bar,
            legend,
            path_colours,
            path_widths,
            caption,
            marks: Vec::new(),
        };
        let mut marks = Vec::new();
        let mut mark = |shape, at: Point2, colour, label: &str| {
            if let Some((x, y)) = layout.to_px(at) {
                let label = layout.label_near(x, y, label);
                marks.push(PointMark {
                    shape,
                    x,
                    y,
                    colour,
                    label,
                });
            }
        };
        for m in &figure.markers {
            mark(
                Shape::Diamond,
                m.at,
                m.colour.unwrap_or(MARKER_COLOUR),
                &m.label,
            );
        }
        if let Some(p) = figure.start {
            mark(Shape::Disc, p, START, "start");
        }
        if let Some(p) = figure.goal {
            mark(Shape::Star, p, GOAL, "goal");
        }
        for m in &extras.marks {
            mark(m.shape, m.at, m.colour, &m.label);
        }
        layout.marks = marks;
        layout
    }

    /// Pixel position of a world point, or `None` when it is not finite.
    pub(crate) fn to_px(&self, p: Point2) -> Option<(f64, f64)> {
        let x = self.map.x + (p.x - self.origin.x) * self.ppm;
        let y = self.map.y + self.map.h - (p.y - self.origin.y) * self.ppm;
        (x.is_finite() && y.is_finite()).then(|| {
            (
                x.clamp(-COORD_LIMIT, COORD_LIMIT),
                y.clamp(-COORD_LIMIT, COORD_LIMIT),
            )
        })
    }

    /// The finite points of `points` in pixels (non-finite ones skipped).
    pub(crate) fn polyline(&self, points: &[Point2]) -> Vec<(f64, f64)> {
        points.iter().filter_map(|&p| self.to_px(p)).collect()
    }

    /// Places `label` next to the mark at pixel (`x`, `y`): above right, flipped left or below to
    /// stay inside the map. `None` for an empty label or a mark outside the map.
    pub(crate) fn label_near(&self, x: f64, y: f64, label: &str) -> Option<Text> {
        let text = clean_text(label);
        if text.trim().is_empty() || !self.map.contains(x, y) {
            return None;
        }
        let w = font::text_width(&text, self.text_scale);
        let h = f64::from(font::HEIGHT * self.text_scale);
        let mut lx = x + LABEL_OFFSET;
        if lx + w > self.map.x + self.map.w {
            lx = (x - LABEL_OFFSET - w).max(self.map.x);
        }
        let mut ly = y - LABEL_OFFSET / 2.0 - h;
        if ly < self.map.y {
            ly = y + LABEL_OFFSET / 2.0;
        }
        Some(Text {
            x: lx.round(),
            y: ly.round(),
            text,
        })
    }
}

/// Side of a legend patch swatch at text scale `s` (px): the cap height, 8 to 16 px.
pub(crate) fn patch_side(s: u32) -> f64 {
    f64::from(font::HEIGHT * s).clamp(8.0, 16.0)
}

/// Vertices of the goal star centred at (`x`, `y`) (px): ten points, outer and inner in turn,
/// starting at the top.
pub(crate) fn star(x: f64, y: f64) -> [(f64, f64); 10] {
    std::array::from_fn(|i| {
        let r = if i % 2 == 0 {
            style::GOAL_OUTER
        } else {
            style::GOAL_INNER
        };
        let a = -std::f64::consts::FRAC_PI_2 + i as f64 * std::f64::consts::PI / 5.0;
        (x + r * a.cos(), y + r * a.sin())
    })
}

/// Vertices of a marker diamond centred at (`x`, `y`) (px): top, right, bottom, left.
pub(crate) fn diamond(x: f64, y: f64) -> [(f64, f64); 4] {
    let r = style::MARKER_RADIUS;
    [(x, y - r), (x + r, y), (x, y + r), (x - r, y)]
}

/// Vertices of a collision cross centred at (`x`, `y`) (px): an "x" of two bars
/// `2 CROSS_HALF_WIDTH` thick reaching `CROSS_RADIUS` from the centre along the diagonals.
pub(crate) fn cross(x: f64, y: f64) -> [(f64, f64); 12] {
    let (r, h) = (style::CROSS_RADIUS, style::CROSS_HALF_WIDTH);
    // A plus sign, counter-clockwise from the right arm, then turned by 45 degrees.
    let plus = [
        (r, -h),
        (r, h),
        (h, h),
        (h, r),
        (-h, r),
        (-h, h),
        (-r, h),
        (-r, -h),
        (-h, -h),
        (-h, -r),
        (h, -r),
        (h, -h),
    ];
    let c = std::f64::consts::FRAC_1_SQRT_2;
    plus.map(|(px, py)| (x + c * (px - py), y + c * (px + py)))
}

/// Offsets of each panel of a multi-panel figure, and the total size: panels fill rows of
/// `columns` cells, every cell as large as the largest panel, each panel centred in its cell.
pub(crate) fn panel_offsets(layouts: &[Layout], columns: usize) -> (Vec<(f64, f64)>, f64, f64) {
    let columns = columns.clamp(1, layouts.len().max(1));
    let cell_w = layouts.iter().map(|l| l.width).fold(0.0, f64::max);
    let cell_h = layouts.iter().map(|l| l.height).fold(0.0, f64::max);
    let offsets = layouts
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let (col, row) = ((i % columns) as f64, (i / columns) as f64);
            (
                col * cell_w + ((cell_w - l.width) / 2.0).floor(),
                row * cell_h,
            )
        })
        .collect();
    let rows = layouts.len().div_ceil(columns) as f64;
    (offsets, columns as f64 * cell_w, rows * cell_h)
}

/// The pixel position at which `point_in_world` is drawn in the image of `figure` rendered with
/// `options` (x right, y down, from the image's top-left corner), or `None` when the point is not
/// finite. Use it to annotate or test rendered images.
pub fn pixel_from_world(
    figure: &PlanFigure<'_>,
    options: &RenderOptions,
    point_in_world: Point2,
) -> Option<(f64, f64)> {
    Layout::new(figure, options).to_px(point_in_world)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_bar_lengths_are_round() {
        let l = |w| scale_bar_length(w).map(|(_, s)| s);
        assert_eq!(l(4.0).as_deref(), Some("1 m"));
        assert_eq!(l(2.0).as_deref(), Some("0.5 m"));
        assert_eq!(l(19.2).as_deref(), Some("5 m"));
        assert_eq!(l(50.0).as_deref(), Some("10 m"));
        assert_eq!(l(0.1).as_deref(), Some("0.02 m"));
        assert_eq!(l(1000.0).as_deref(), Some("200 m"));
        assert_eq!(l(0.0), None);
        assert_eq!(l(f64::NAN), None);
        assert_eq!(l(f64::INFINITY), None);
        assert_eq!(l(1e-300), None);
    }

    #[test]
    fn clean_text_drops_control_characters() {
        assert_eq!(clean_text("a\nb\u{0}c\u{fffe}"), "a b c ");
        assert_eq!(clean_text("A* (safe) 100%"), "A* (safe) 100%");
    }

    #[test]
    fn panels_fill_rows() {
        let g = OccupancyGrid::new(10, 10, 0.1, Point2::default()).unwrap();
        let f = PlanFigure::new(&g);
        let l = Layout::new(&f, &RenderOptions::default());
        let ls = vec![l.clone(), l.clone(), l.clone()];
        let (offs, w, h) = panel_offsets(&ls, 2);
        assert_eq!(w, 2.0 * l.width);
        assert_eq!(h, 2.0 * l.height);
        assert_eq!(offs[2], (0.0, l.height));
        // Zero columns are read as one.
        let (_, w, h) = panel_offsets(&ls, 0);
        assert_eq!((w, h), (l.width, 3.0 * l.height));
    }
}
