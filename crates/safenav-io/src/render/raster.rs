//! PNG output: the grid rasterised cell by cell (nearest neighbour), then paths and symbols drawn
//! with tiny-skia's anti-aliased strokes, and text in the built-in 5 x 7 bitmap font.

use safenav::OccupancyGrid;
use tiny_skia::{
    FillRule, LineCap, LineJoin, Mask, Paint, Path, PathBuilder, Pixmap, Rect, Stroke, StrokeDash,
    Transform,
};

use super::error::{MAX_IMAGE_PIXELS, RenderError};
use super::figure::{FigurePath, PlanFigure, Rgb};
use super::font;
use super::layout::{self, Layout, PointMark, Shape, Swatch, Text, panel_offsets};
use super::overlay::{self, ObstacleMark, Overlay, Sweep};
use super::style::{
    self, FREE, GRID_LINE, INK, KEY_NODE_RADIUS, KEY_NODE_WIDTH, LEGEND_FRAME, OUTLINE_WIDTH,
    PATH_WIDTH, RenderOptions, START_RADIUS,
};

/// Renders `figure` as PNG bytes (8-bit RGB).
///
/// The image has the same layout as [`render_svg`](crate::render_svg)'s output. Fails only when
/// the image would exceed [`MAX_IMAGE_PIXELS`] or the encoder fails.
pub fn render_png(
    figure: &PlanFigure<'_>,
    options: &RenderOptions,
) -> Result<Vec<u8>, RenderError> {
    let layout = Layout::new(figure, options);
    let pixmap = draw(figure, &layout, &Overlay::default())?;
    encode_pixmap(&pixmap)
}

/// Renders several figures side by side as one PNG, `columns` panels per row (0 counts as 1),
/// in the order given; every panel cell is as large as the largest panel.
pub fn render_panels_png(
    figures: &[PlanFigure<'_>],
    columns: usize,
    options: &RenderOptions,
) -> Result<Vec<u8>, RenderError> {
    if figures.is_empty() {
        return Err(RenderError::NoFigures);
    }
    let layouts: Vec<Layout> = figures.iter().map(|f| Layout::new(f, options)).collect();
    let (offsets, width, height) = panel_offsets(&layouts, columns);
    let mut canvas = new_pixmap(width, height)?;
    for ((figure, layout), (dx, dy)) in figures.iter().zip(&layouts).zip(offsets) {
        let panel = draw(figure, layout, &Overlay::default())?;
        blit(&mut canvas, &panel, dx as usize, dy as usize);
    }
    encode_pixmap(&canvas)
}

/// The grid alone at one pixel per cell (row 0 at the bottom of the image), as PNG bytes; the SVG
/// writer embeds it for maps too detailed for vector cells. 8-bit greyscale (every cell colour
/// is a grey), or 8-bit RGB when `truth` makes some cells unmapped.
pub(crate) fn grid_png(
    grid: &OccupancyGrid,
    truth: Option<&OccupancyGrid>,
) -> Result<Vec<u8>, RenderError> {
    let (w, h) = (grid.width(), grid.height());
    if w == 0 || h == 0 || (w as u64).saturating_mul(h as u64) > MAX_IMAGE_PIXELS {
        return Err(RenderError::ImageTooLarge {
            width: w as u64,
            height: h as u64,
        });
    }
    let truth = truth.filter(|t| overlay::any_unmapped(grid, t));
    let colour = |x, y| {
        overlay::cell_colour(
            overlay::state_at(grid, x, y),
            truth.and_then(|t| overlay::state_at(t, x, y)),
        )
    };
    if truth.is_some() {
        let mut rgb = Vec::with_capacity(w * h * 3);
        for y in (0..h).rev() {
            rgb.extend((0..w).flat_map(|x| {
                let Rgb(r, g, b) = colour(x, y);
                [r, g, b]
            }));
        }
        return encode(w as u32, h as u32, png::ColorType::Rgb, &rgb);
    }
    let mut grey = Vec::with_capacity(w * h);
    for y in (0..h).rev() {
        grey.extend((0..w).map(|x| colour(x, y).0));
    }
    encode(w as u32, h as u32, png::ColorType::Grayscale, &grey)
}

/// Encodes an opaque pixmap as 8-bit RGB PNG (premultiplied = straight colour when opaque).
pub(crate) fn encode_pixmap(pixmap: &Pixmap) -> Result<Vec<u8>, RenderError> {
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|px| [px[0], px[1], px[2]])
        .collect();
    encode(pixmap.width(), pixmap.height(), png::ColorType::Rgb, &rgb)
}

/// Raw image data up to this size is compressed at zlib's default level (small files); larger data
/// at level 1, which is about eight times faster on big or noisy maps (a 4000 x 4000 px figure in
/// well under 0.1 s) for files about twice as large.
const BALANCED_MAX_BYTES: usize = 8 << 20;

/// PNG-encodes 8-bit samples (adaptive row filters; deflate level by size, see
/// [`BALANCED_MAX_BYTES`]).
fn encode(
    width: u32,
    height: u32,
    colour: png::ColorType,
    data: &[u8],
) -> Result<Vec<u8>, RenderError> {
    let err = |e: png::EncodingError| RenderError::Encode(e.to_string());
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(colour);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Balanced);
    if data.len() > BALANCED_MAX_BYTES {
        encoder.set_deflate_compression(png::DeflateCompression::Level(1));
    }
    let mut writer = encoder.write_header().map_err(err)?;
    writer.write_image_data(data).map_err(err)?;
    writer.finish().map_err(err)?;
    Ok(out)
}

/// A white pixmap of `width` x `height` px, refusing sizes over [`MAX_IMAGE_PIXELS`].
pub(crate) fn new_pixmap(width: f64, height: f64) -> Result<Pixmap, RenderError> {
    let (w, h) = (width.max(1.0) as u64, height.max(1.0) as u64);
    let too_large = RenderError::ImageTooLarge {
        width: w,
        height: h,
    };
    if w.saturating_mul(h) > MAX_IMAGE_PIXELS {
        return Err(too_large);
    }
    let mut pixmap = Pixmap::new(w as u32, h as u32).ok_or(too_large)?;
    pixmap.fill(tiny_skia::Color::WHITE);
    Ok(pixmap)
}

/// Copies `src` into `dst` with its top-left corner at (`x`, `y`), clipped to `dst`.
fn blit(dst: &mut Pixmap, src: &Pixmap, x: usize, y: usize) {
    let (dw, sw) = (dst.width() as usize, src.width() as usize);
    if x >= dw {
        return;
    }
    let n = sw.min(dw - x) * 4;
    let dst_data = dst.data_mut();
    for (row, src_row) in src.data().chunks_exact(sw * 4).enumerate() {
        let start = ((y + row) * dw + x) * 4;
        if let (Some(d), Some(s)) = (dst_data.get_mut(start..start + n), src_row.get(..n)) {
            d.copy_from_slice(s);
        }
    }
}

/// Fills the whole-pixel rectangle (`x`, `y`, `w`, `h`) with an opaque colour, clipped.
pub(crate) fn fill_px(pixmap: &mut Pixmap, x: f64, y: f64, w: f64, h: f64, c: Rgb) {
    let (pw, ph) = (f64::from(pixmap.width()), f64::from(pixmap.height()));
    let (x0, y0) = (x.floor().clamp(0.0, pw), y.floor().clamp(0.0, ph));
    let (x1, y1) = (
        (x + w).floor().clamp(0.0, pw),
        (y + h).floor().clamp(0.0, ph),
    );
    if x1 <= x0 || y1 <= y0 {
        return;
    }
    let stride = pixmap.width() as usize * 4;
    let (x0, x1) = (x0 as usize * 4, x1 as usize * 4);
    let data = pixmap.data_mut();
    for row in y0 as usize..y1 as usize {
        if let Some(span) = data.get_mut(row * stride + x0..row * stride + x1) {
            for px in span.chunks_exact_mut(4) {
                px.copy_from_slice(&[c.0, c.1, c.2, 255]);
            }
        }
    }
}

/// Draws the whole figure, with `overlay`'s layers, into a new pixmap: the map, swept bands,
/// paths, moving obstacles, marks, then title, scale bar and legend.
pub(crate) fn draw(
    figure: &PlanFigure<'_>,
    layout: &Layout,
    overlay: &Overlay<'_>,
) -> Result<Pixmap, RenderError> {
    let mut pixmap = new_pixmap(layout.width, layout.height)?;
    draw_map(&mut pixmap, layout, figure.grid, overlay.truth);
    let clip = map_clip(&pixmap, layout);
    let clip = clip.as_ref();
    for sweep in &overlay.sweeps {
        draw_sweep(&mut pixmap, sweep, clip);
    }
    for (i, path) in figure.paths.iter().enumerate() {
        draw_path(&mut pixmap, layout, i, path, clip);
    }
    for o in &overlay.obstacles {
        draw_obstacle(&mut pixmap, o, clip);
    }
    draw_marks(&mut pixmap, layout, &layout.marks, clip);
    draw_chrome(&mut pixmap, layout);
    Ok(pixmap)
}

/// The map: the grid (unmapped cells of `truth` in their own colour), grid lines, the frame.
pub(crate) fn draw_map(
    pixmap: &mut Pixmap,
    layout: &Layout,
    grid: &OccupancyGrid,
    truth: Option<&OccupancyGrid>,
) {
    rasterise_grid(pixmap, layout, grid, truth);
    if layout.grid_lines {
        draw_grid_lines(pixmap, layout, grid);
    }
    let m = layout.map;
    // Map frame, just outside the map.
    fill_px(pixmap, m.x - 1.0, m.y - 1.0, m.w + 2.0, 1.0, INK);
    fill_px(pixmap, m.x - 1.0, m.y + m.h, m.w + 2.0, 1.0, INK);
    fill_px(pixmap, m.x - 1.0, m.y, 1.0, m.h, INK);
    fill_px(pixmap, m.x + m.w, m.y, 1.0, m.h, INK);
}

/// Path `index` of the figure: its polyline (a dot for a single point) and key-node circles.
pub(crate) fn draw_path(
    pixmap: &mut Pixmap,
    layout: &Layout,
    index: usize,
    path: &FigurePath,
    clip: Option<&Mask>,
) {
    let colour = layout.path_colours.get(index).copied().unwrap_or(INK);
    let width = layout.path_widths.get(index).copied().unwrap_or(PATH_WIDTH);
    let points = layout.polyline(&path.points);
    stroke_polyline(pixmap, &points, colour, width, path.dashed, clip);
    let ring = line_stroke(KEY_NODE_WIDTH, false);
    for (x, y) in layout.polyline(&path.key_nodes) {
        stroke_shape(pixmap, circle(x, y, KEY_NODE_RADIUS), colour, &ring, clip);
    }
}

/// A pixel polyline `width` px wide (round caps unless dashed); a single point is a dot.
pub(crate) fn stroke_polyline(
    pixmap: &mut Pixmap,
    points: &[(f64, f64)],
    colour: Rgb,
    width: f64,
    dashed: bool,
    clip: Option<&Mask>,
) {
    match points {
        [] => {}
        [(x, y)] => fill_shape(pixmap, circle(*x, *y, width), colour, clip),
        _ => {
            let stroke = line_stroke(width, dashed);
            stroke_shape(pixmap, polyline(points, false), colour, &stroke, clip);
        }
    }
}

/// A band swept by a moving obstacle.
pub(crate) fn draw_sweep(pixmap: &mut Pixmap, sweep: &Sweep, clip: Option<&Mask>) {
    let mut stroke = line_stroke(sweep.width, false);
    if sweep.square {
        stroke.line_cap = LineCap::Square;
        stroke.line_join = LineJoin::Miter;
    }
    match sweep.points.as_slice() {
        [] => {}
        [(x, y)] => {
            let o = ObstacleMark {
                x: *x,
                y: *y,
                half: sweep.width / 2.0,
                square: sweep.square,
            };
            fill_shape(pixmap, obstacle_path(&o), style::SWEEP_COLOUR, clip);
        }
        points => stroke_shape(
            pixmap,
            polyline(points, false),
            style::SWEEP_COLOUR,
            &stroke,
            clip,
        ),
    }
}

/// A moving obstacle: a filled red square or disc of its true size.
pub(crate) fn draw_obstacle(pixmap: &mut Pixmap, o: &ObstacleMark, clip: Option<&Mask>) {
    fill_shape(pixmap, obstacle_path(o), style::OBSTACLE_COLOUR, clip);
}

fn obstacle_path(o: &ObstacleMark) -> Option<Path> {
    if o.square {
        let side = (2.0 * o.half) as f32;
        let rect = Rect::from_xywh((o.x - o.half) as f32, (o.y - o.half) as f32, side, side)?;
        Some(PathBuilder::from_rect(rect))
    } else {
        circle(o.x, o.y, o.half)
    }
}

/// The outline of a point mark of `shape` centred at (`x`, `y`).
fn mark_path(shape: Shape, x: f64, y: f64) -> Option<Path> {
    match shape {
        Shape::Disc => circle(x, y, START_RADIUS),
        Shape::Star => polyline(&layout::star(x, y), true),
        Shape::Diamond => polyline(&layout::diamond(x, y), true),
        Shape::Cross => polyline(&layout::cross(x, y), true),
    }
}

/// A filled, ink-outlined point mark.
fn draw_mark_shape(pixmap: &mut Pixmap, shape: Shape, x: f64, y: f64, c: Rgb, clip: Option<&Mask>) {
    if let Some(path) = mark_path(shape, x, y) {
        let outline = line_stroke(OUTLINE_WIDTH, false);
        fill_shape(pixmap, Some(path.clone()), c, clip);
        stroke_shape(pixmap, Some(path), INK, &outline, clip);
    }
}

/// A hollow ring of `RING_RADIUS` px around (`x`, `y`).
pub(crate) fn draw_ring(pixmap: &mut Pixmap, x: f64, y: f64, c: Rgb, clip: Option<&Mask>) {
    let stroke = line_stroke(style::RING_WIDTH, false);
    stroke_shape(pixmap, circle(x, y, style::RING_RADIUS), c, &stroke, clip);
}

/// Point marks, then their labels on top.
pub(crate) fn draw_marks(
    pixmap: &mut Pixmap,
    layout: &Layout,
    marks: &[PointMark],
    clip: Option<&Mask>,
) {
    for mark in marks {
        draw_mark_shape(pixmap, mark.shape, mark.x, mark.y, mark.colour, clip);
    }
    for label in marks.iter().filter_map(|m| m.label.as_ref()) {
        draw_text(pixmap, label, layout.text_scale, true);
    }
}

/// Title, scale bar and legend.
pub(crate) fn draw_chrome(pixmap: &mut Pixmap, layout: &Layout) {
    let s = layout.text_scale;
    if let Some(title) = &layout.title {
        draw_text(pixmap, title, s, false);
    }
    if let Some(bar) = &layout.scale_bar {
        let (x, y, len) = (bar.x, bar.y.floor(), bar.length_px.round());
        fill_px(pixmap, x, y - 1.0, len, 2.0, INK);
        fill_px(pixmap, x, y - 4.0, 2.0, 8.0, INK);
        fill_px(pixmap, x + len - 2.0, y - 4.0, 2.0, 8.0, INK);
        draw_text(pixmap, &bar.label, s, false);
    }
    if let Some(legend) = &layout.legend {
        let f = legend.frame;
        fill_px(pixmap, f.x, f.y, f.w, f.h, FREE);
        fill_px(pixmap, f.x, f.y, f.w, 1.0, LEGEND_FRAME);
        fill_px(pixmap, f.x, f.y + f.h - 1.0, f.w, 1.0, LEGEND_FRAME);
        fill_px(pixmap, f.x, f.y, 1.0, f.h, LEGEND_FRAME);
        fill_px(pixmap, f.x + f.w - 1.0, f.y, 1.0, f.h, LEGEND_FRAME);
        for e in &legend.entries {
            let cx = (e.x0 + e.x1) / 2.0;
            match e.swatch {
                Swatch::Line {
                    dashed,
                    key_nodes,
                    width,
                } => {
                    let stroke = line_stroke(width, dashed);
                    let swatch = polyline(&[(e.x0, e.y), (e.x1, e.y)], false);
                    stroke_shape(pixmap, swatch, e.colour, &stroke, None);
                    if key_nodes {
                        let ring = line_stroke(KEY_NODE_WIDTH, false);
                        let c = circle(cx, e.y, KEY_NODE_RADIUS);
                        stroke_shape(pixmap, c, e.colour, &ring, None);
                    }
                }
                Swatch::Patch => {
                    let side = layout::patch_side(s);
                    let (x, y) = ((cx - side / 2.0).round(), (e.y - side / 2.0).round());
                    fill_px(pixmap, x, y, side, side, e.colour);
                }
                Swatch::Mark(shape) => draw_mark_shape(pixmap, shape, cx, e.y, e.colour, None),
                Swatch::Ring => {
                    let stroke = line_stroke(style::RING_WIDTH, false);
                    let c = circle(cx, e.y, style::LEGEND_RING_RADIUS);
                    stroke_shape(pixmap, c, e.colour, &stroke, None);
                }
            }
            draw_text(pixmap, &e.label, s, false);
        }
    }
}

/// Fills the map rectangle with the cells' colours, each pixel taking the cell under its centre
/// (cells free on `grid` but blocked in `truth` in the unmapped colour).
fn rasterise_grid(
    pixmap: &mut Pixmap,
    layout: &Layout,
    grid: &OccupancyGrid,
    truth: Option<&OccupancyGrid>,
) {
    let (w, h) = (grid.width(), grid.height());
    if w == 0 || h == 0 {
        return;
    }
    let m = layout.map;
    let (pw, ph) = (pixmap.width() as usize, pixmap.height() as usize);
    let px0 = (m.x.max(0.0) as usize).min(pw);
    let px1 = ((m.x + m.w).ceil().max(0.0) as usize).min(pw);
    let py0 = (m.y.max(0.0) as usize).min(ph);
    let py1 = ((m.y + m.h).ceil().max(0.0) as usize).min(ph);
    // Cell column under each pixel column.
    let columns: Vec<usize> = (px0..px1)
        .map(|px| (((px as f64 + 0.5 - m.x) / layout.ppc).floor().max(0.0) as usize).min(w - 1))
        .collect();
    let stride = pw * 4;
    let data = pixmap.data_mut();
    let mut row_colours = vec![[0u8; 4]; w];
    let mut cached_row = usize::MAX;
    for py in py0..py1 {
        let from_top =
            (((py as f64 + 0.5 - m.y) / layout.ppc).floor().max(0.0) as usize).min(h - 1);
        let y = h - 1 - from_top;
        if y != cached_row {
            for (x, c) in row_colours.iter_mut().enumerate() {
                let Rgb(r, g, b) = overlay::cell_colour(
                    overlay::state_at(grid, x, y),
                    truth.and_then(|t| overlay::state_at(t, x, y)),
                );
                *c = [r, g, b, 255];
            }
            cached_row = y;
        }
        let Some(out) = data.get_mut(py * stride + px0 * 4..py * stride + px1 * 4) else {
            continue;
        };
        for (px, &cx) in out.chunks_exact_mut(4).zip(&columns) {
            if let Some(c) = row_colours.get(cx) {
                px.copy_from_slice(c);
            }
        }
    }
}

/// One-pixel lines between cells.
fn draw_grid_lines(pixmap: &mut Pixmap, layout: &Layout, grid: &OccupancyGrid) {
    let m = layout.map;
    for i in 1..grid.width() {
        let x = (m.x + i as f64 * layout.ppc).floor();
        fill_px(pixmap, x, m.y, 1.0, m.h, GRID_LINE);
    }
    for j in 1..grid.height() {
        let y = (m.y + j as f64 * layout.ppc).floor();
        fill_px(pixmap, m.x, y, m.w, 1.0, GRID_LINE);
    }
}

/// A mask that keeps drawing inside the map.
pub(crate) fn map_clip(pixmap: &Pixmap, layout: &Layout) -> Option<Mask> {
    let m = layout.map;
    let rect = Rect::from_xywh(m.x as f32, m.y as f32, m.w as f32, m.h as f32)?;
    let mut mask = Mask::new(pixmap.width(), pixmap.height())?;
    mask.fill_path(
        &PathBuilder::from_rect(rect),
        FillRule::Winding,
        false,
        Transform::identity(),
    );
    Some(mask)
}

pub(crate) fn line_stroke(width: f64, dashed: bool) -> Stroke {
    Stroke {
        width: width as f32,
        line_cap: if dashed {
            LineCap::Butt
        } else {
            LineCap::Round
        },
        line_join: LineJoin::Round,
        dash: if dashed {
            StrokeDash::new(style::DASH.iter().map(|&d| d as f32).collect(), 0.0)
        } else {
            None
        },
        ..Stroke::default()
    }
}

pub(crate) fn circle(x: f64, y: f64, r: f64) -> Option<Path> {
    PathBuilder::from_circle(x as f32, y as f32, r as f32)
}

pub(crate) fn polyline(points: &[(f64, f64)], closed: bool) -> Option<Path> {
    let mut pb = PathBuilder::new();
    let (first, rest) = points.split_first()?;
    pb.move_to(first.0 as f32, first.1 as f32);
    for p in rest {
        pb.line_to(p.0 as f32, p.1 as f32);
    }
    if closed {
        pb.close();
    }
    pb.finish()
}

fn paint(c: Rgb) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(c.0, c.1, c.2, 255);
    paint.anti_alias = true;
    paint
}

pub(crate) fn fill_shape(pixmap: &mut Pixmap, shape: Option<Path>, c: Rgb, clip: Option<&Mask>) {
    if let Some(shape) = shape {
        let t = Transform::identity();
        pixmap.fill_path(&shape, &paint(c), FillRule::Winding, t, clip);
    }
}

pub(crate) fn stroke_shape(
    pixmap: &mut Pixmap,
    shape: Option<Path>,
    c: Rgb,
    stroke: &Stroke,
    clip: Option<&Mask>,
) {
    if let Some(shape) = shape {
        pixmap.stroke_path(&shape, &paint(c), stroke, Transform::identity(), clip);
    }
}

/// Draws `text` in the bitmap font, in ink; with `halo`, on a one-pixel white outline so it reads
/// over obstacles.
pub(crate) fn draw_text(pixmap: &mut Pixmap, text: &Text, scale: u32, halo: bool) {
    let s = f64::from(scale);
    if halo {
        font::for_each_pixel(&text.text, text.x, text.y, scale, |x, y| {
            fill_px(pixmap, x - 1.0, y - 1.0, s + 2.0, s + 2.0, FREE);
        });
    }
    font::for_each_pixel(&text.text, text.x, text.y, scale, |x, y| {
        fill_px(pixmap, x, y, s, s, INK);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oversized_images_are_refused() {
        assert!(matches!(
            new_pixmap(1e6, 1e6),
            Err(RenderError::ImageTooLarge { .. })
        ));
        assert!(new_pixmap(0.0, f64::NAN).is_ok());
    }

    #[test]
    fn fill_px_clips() {
        let mut p = new_pixmap(4.0, 4.0).unwrap();
        fill_px(&mut p, -10.0, -10.0, 12.0, 12.0, INK);
        fill_px(&mut p, 3.0, 3.0, 100.0, 100.0, INK);
        fill_px(&mut p, f64::NAN, 0.0, 1.0, 1.0, INK);
        let dark = p.pixels().iter().filter(|c| c.red() == INK.0).count();
        assert_eq!(dark, 5);
    }
}
