//! Animated GIFs of one simulated run ([`render_run_gif`]).
//!
//! Each frame shows one trace row: the map with its unmapped cells, the global path and its key
//! nodes with the current local goal highlighted, the moving obstacles where they were at that
//! time, the driven trajectory so far, the predicted trajectory the controller chose at that
//! time (faint), the robot's footprint disc with a heading tick (and, on the last frame of a run
//! that collided, the still figure's cross), and a caption line
//! (`t = 3.2 s  v = 0.41 m/s  w = -0.12 rad/s  mode: heading-first`).
//!
//! How it stays small and fast: the map, global path, start, goal, title and legend are drawn
//! once; the trajectory is extended on a persistent layer; each frame copies that layer, draws
//! the moving parts, maps its pixels onto a fixed palette (only pixels that differ from the
//! static picture are looked up, memoised), and is stored as the rectangle that changed since
//! the previous frame, with unchanged pixels transparent. A 300-frame animation of a 20 x 20
//! map is a few hundred kB and takes a few tens of milliseconds in release builds.

use safenav::{OccupancyGrid, Point2, SimOutcome, SimResult, TraceRow};
use tiny_skia::{Mask, Pixmap};

use super::error::{MAX_IMAGE_PIXELS, RenderError};
use super::figure::{FigurePath, PlanFigure, Rgb};
use super::layout::{self, Layout, LayoutExtras, LegendItem, PointMark, Shape, Swatch, Text};
use super::overlay;
use super::quantise::{Quantiser, blend};
use super::raster::{self, circle, fill_shape, line_stroke, polyline, stroke_shape};
use super::run_figure::{RunFigure, fixed, world_legend};
use super::style::{
    FREE, GLOBAL_PATH_WIDTH, GOAL, GRID_LINE, HEADING_REACH, HEADING_WIDTH, INK, LEGEND_FRAME,
    MARKER_COLOUR, MIN_ROBOT_RADIUS, OBSTACLE_COLOUR, OCCUPIED, OUTLINE_WIDTH, PATH_WIDTH,
    PIXELS_PER_CELL_RANGE, PREDICTED_WIDTH, ROBOT_COLOUR, RenderOptions, START, UNKNOWN,
    UNMAPPED_COLOUR,
};

/// Target map width of the automatic animation scale (px): with the margins, GIFs of small and
/// medium maps stay at most about 400 px wide.
pub const ANIMATION_TARGET_WIDTH_PX: f64 = 360.0;
/// Largest automatic animation scale (px per cell).
pub const ANIMATION_MAX_PIXELS_PER_CELL: f64 = 20.0;
/// The last frame of an animation is shown at least this long (s), so the outcome can be read
/// before the animation loops.
pub const ANIMATION_FINAL_HOLD_S: f64 = 1.0;

/// How to animate a run. `Default`: 10 frames per second, at most 300 frames, automatic scale,
/// a robot of radius 0.05 m (the simulator's default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimationOptions {
    /// Frames per second of playback; clamped to 1..=50 (GIF delays are whole hundredths of a
    /// second); not finite or <= 0 counts as 10. Each frame shows one trace row, so a run
    /// recorded every 0.1 s plays in real time at 10 fps unless frames were dropped.
    pub fps: f64,
    /// At most this many frames (0 counts as 1): a longer trace is subsampled evenly, always
    /// keeping its first and last rows.
    pub max_frames: usize,
    /// Scale in pixels per grid cell. `None` (default): [`auto_animation_pixels_per_cell`].
    /// Explicit values are clamped into [`PIXELS_PER_CELL_RANGE`]; not finite counts as `None`.
    pub pixels_per_cell: Option<f64>,
    /// Radius of the robot's footprint disc (m); drawn at least 2.5 px wide so it stays visible.
    pub robot_radius_m: f64,
}

impl Default for AnimationOptions {
    fn default() -> Self {
        Self {
            fps: 10.0,
            max_frames: 300,
            pixels_per_cell: None,
            robot_radius_m: 0.05,
        }
    }
}

impl AnimationOptions {
    /// The scale used for `grid` (px per cell), after resolving `None` and clamping.
    pub fn resolved_pixels_per_cell(&self, grid: &OccupancyGrid) -> f64 {
        match self.pixels_per_cell {
            Some(p) if p.is_finite() => p.clamp(PIXELS_PER_CELL_RANGE.0, PIXELS_PER_CELL_RANGE.1),
            _ => auto_animation_pixels_per_cell(grid),
        }
    }

    /// The delay of each frame in hundredths of a second.
    fn delay_cs(&self) -> u16 {
        let fps = if self.fps.is_finite() && self.fps > 0.0 {
            self.fps.clamp(1.0, 50.0)
        } else {
            10.0
        };
        (100.0 / fps).round() as u16
    }
}

/// The automatic animation scale for `grid` (px per cell): the map about
/// [`ANIMATION_TARGET_WIDTH_PX`] wide (and at most 1.5 times that tall), a whole number from 1 to
/// [`ANIMATION_MAX_PIXELS_PER_CELL`], or below one pixel per cell for maps wider than that.
pub fn auto_animation_pixels_per_cell(grid: &OccupancyGrid) -> f64 {
    let by_width = ANIMATION_TARGET_WIDTH_PX / grid.width().max(1) as f64;
    let by_height = 1.5 * ANIMATION_TARGET_WIDTH_PX / grid.height().max(1) as f64;
    let p = by_width.min(by_height);
    let p = if p >= 1.0 { p.floor() } else { p };
    p.clamp(PIXELS_PER_CELL_RANGE.0, ANIMATION_MAX_PIXELS_PER_CELL)
}

/// The trace rows shown by at most `max_frames` frames of a trace of `n` rows: all of them, or
/// `max_frames` rows evenly spread (rounded), the first and the last always included.
pub(crate) fn frame_rows(n: usize, max_frames: usize) -> Vec<usize> {
    if n == 0 {
        return Vec::new();
    }
    let m = max_frames.clamp(1, n);
    if m == n {
        return (0..n).collect();
    }
    if m == 1 {
        return vec![n - 1];
    }
    let (span, steps) = ((n - 1) as u128, (m - 1) as u128);
    (0..m as u128)
        .map(|k| ((k * span + steps / 2) / steps) as usize)
        .collect()
}

/// The caption of one trace row.
fn caption(row: &TraceRow) -> String {
    let mode = row
        .weight_mode
        .as_deref()
        .filter(|m| !m.trim().is_empty())
        .unwrap_or("-");
    layout::clean_text(&format!(
        "t = {} s  v = {} m/s  w = {} rad/s  mode: {mode}",
        fixed(row.t_s, 1),
        fixed(row.v_m_s, 2),
        fixed(row.omega_rad_s, 2)
    ))
}

/// Caption of the single frame of a run without a trace.
const NO_TRACE: &str = "no trace";

/// Everything about an animation that is decided before drawing.
struct Scene<'f, 'a> {
    figure: &'f RunFigure<'a>,
    result: &'a SimResult,
    layout: Layout,
    /// The global path as drawn (path 0 of the layout), if any.
    global: Option<FigurePath>,
    colour: Rgb,
    faint: Rgb,
    /// Trace row of each frame (`None`: the one frame of an empty trace), and its caption.
    frames: Vec<(Option<usize>, String)>,
}

impl<'f, 'a> Scene<'f, 'a> {
    fn new(
        figure: &'f RunFigure<'a>,
        run_index: usize,
        options: &AnimationOptions,
    ) -> Result<Self, RenderError> {
        let track = figure.runs.get(run_index).ok_or(RenderError::NoSuchRun {
            index: run_index,
            runs: figure.runs.len(),
        })?;
        let result = track.result;
        let colour = figure.run_colours().get(run_index).copied().unwrap_or(INK);
        let faint = blend(colour, FREE, 0.5);
        let rows = frame_rows(result.trace.len(), options.max_frames);
        let frames: Vec<(Option<usize>, String)> = if rows.is_empty() {
            vec![(None, NO_TRACE.to_owned())]
        } else {
            rows.into_iter()
                .map(|i| {
                    (
                        Some(i),
                        result.trace.get(i).map_or_else(String::new, caption),
                    )
                })
                .collect()
        };
        let longest = frames
            .iter()
            .map(|(_, c)| c)
            .fold("", |a, b| {
                if b.chars().count() > a.chars().count() {
                    b
                } else {
                    a
                }
            })
            .to_owned();

        let mut plan = PlanFigure::new(figure.grid);
        plan.title = figure.title.clone();
        plan.start = Some(figure.start.position());
        plan.goal = Some(figure.goal);
        let mut extras = LayoutExtras {
            caption: Some(longest),
            ..LayoutExtras::default()
        };
        let global = figure.drawn_global_path();
        if let Some(g) = &global {
            plan.paths.push(g.clone());
            extras.path_widths.push(GLOBAL_PATH_WIDTH);
        }
        // The trajectory is drawn frame by frame; the path is here for its legend row.
        plan.paths.push(FigurePath {
            label: RunFigure::run_label(track),
            colour: Some(colour),
            ..FigurePath::default()
        });
        if !result.predicted.is_empty() {
            extras.legend.push(LegendItem {
                label: "predicted".into(),
                colour: faint,
                swatch: Swatch::Line {
                    dashed: false,
                    key_nodes: false,
                    width: PREDICTED_WIDTH,
                },
            });
        }
        extras.legend.push(LegendItem {
            label: "robot".into(),
            colour: ROBOT_COLOUR,
            swatch: Swatch::Mark(Shape::Disc),
        });
        let key_nodes = global.as_ref().map_or(0, |g| g.key_nodes.len());
        if result
            .trace
            .iter()
            .any(|r| r.local_goal_index.is_some_and(|i| i < key_nodes))
        {
            extras.legend.push(LegendItem {
                label: "local goal".into(),
                colour: MARKER_COLOUR,
                swatch: Swatch::Ring,
            });
        }
        extras.legend.extend(world_legend(figure));
        let render_options = RenderOptions {
            pixels_per_cell: Some(options.resolved_pixels_per_cell(figure.grid)),
            ..RenderOptions::default()
        };
        let layout = Layout::with_extras(&plan, &render_options, &extras);
        Ok(Self {
            figure,
            result,
            layout,
            global,
            colour,
            faint,
            frames,
        })
    }
}

/// Renders run `run_index` of `figure` as an animated GIF that loops forever.
///
/// One frame per trace row, at most `options.max_frames` (evenly subsampled, the last row always
/// included; an empty trace gives one frame of the map captioned "no trace"). Every frame is
/// shown `1 / fps` s, the last at least [`ANIMATION_FINAL_HOLD_S`].
///
/// Each frame shows, for its trace row: the map with its unmapped cells, the global path
/// (dashed) and its key nodes, the current local goal ringed (key node `local_goal_index` of the
/// global path, see [`RunFigure`]), the moving obstacles where they were at that time (red
/// squares or discs of their true size), the driven trajectory so far, the predicted trajectory
/// of the last control call recorded at or before that time (faint), the robot's footprint disc
/// ([`AnimationOptions::robot_radius_m`], in [`ROBOT_COLOUR`](crate::ROBOT_COLOUR)) with a heading
/// tick, a cross over it on the last frame of a run that collided, and the caption
/// `t = 3.2 s  v = 0.41 m/s  w = -0.12 rad/s  mode: heading-first` (the row's `weight_mode`, or
/// "-"). Title, legend and scale bar are laid out as in the still figures. Rows whose pose is not
/// finite show no robot and add nothing to the trajectory.
///
/// The colours come from one fixed global palette (fewer than 256 entries: the drawing colours
/// and their anti-aliasing blends, each pixel mapped to the nearest), so the output is
/// deterministic: identical input gives identical bytes. Only what changed since the previous
/// frame is stored.
///
/// Errors: [`RenderError::NoSuchRun`] for a `run_index` past the runs,
/// [`RenderError::ImageTooLarge`] for frames over [`MAX_IMAGE_PIXELS`] or 65535 px a side,
/// [`RenderError::GifEncode`] if the encoder fails.
pub fn render_run_gif(
    figure: &RunFigure<'_>,
    run_index: usize,
    options: &AnimationOptions,
) -> Result<Vec<u8>, RenderError> {
    let scene = Scene::new(figure, run_index, options)?;
    let layout = &scene.layout;
    let (w, h) = (layout.width.max(1.0), layout.height.max(1.0));
    if w > f64::from(u16::MAX) || h > f64::from(u16::MAX) || w * h > MAX_IMAGE_PIXELS as f64 {
        return Err(RenderError::ImageTooLarge {
            width: w as u64,
            height: h as u64,
        });
    }
    let (w16, h16) = (w as u16, h as u16);
    let result = scene.result;

    // The static picture.
    let mut base = raster::new_pixmap(w, h)?;
    let truth = figure.unmapped_truth();
    raster::draw_map(&mut base, layout, figure.grid, truth);
    let clip = raster::map_clip(&base, layout);
    let clip = clip.as_ref();
    if let Some(g) = &scene.global {
        raster::draw_path(&mut base, layout, 0, g, clip);
    }
    raster::draw_marks(&mut base, layout, &layout.marks, clip);
    raster::draw_chrome(&mut base, layout);

    let mut quantiser = Quantiser::new(&[
        UNKNOWN,
        GRID_LINE,
        LEGEND_FRAME,
        START,
        GOAL,
        MARKER_COLOUR,
        UNMAPPED_COLOUR,
        OBSTACLE_COLOUR,
        ROBOT_COLOUR,
        scene
            .global
            .as_ref()
            .and_then(|g| g.colour)
            .unwrap_or(OCCUPIED),
        scene.colour,
        scene.faint,
    ]);
    let mut base_idx = Vec::new();
    quantiser.map_pixels(base.data(), None, &mut base_idx);
    let transparent = quantiser.transparent();

    let err = |e: gif::EncodingError| RenderError::GifEncode(e.to_string());
    let mut out = Vec::new();
    {
        let mut encoder =
            gif::Encoder::new(&mut out, w16, h16, &quantiser.palette_bytes()).map_err(err)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(err)?;

        let mut trail = base.clone();
        let mut frame = base.clone();
        let mut trail_end: Option<usize> = None;
        let mut trail_last_px: Option<(f64, f64)> = None;
        let mut prev: Vec<u8> = Vec::new();
        let mut cur: Vec<u8> = Vec::new();
        let mut rect: Vec<u8> = Vec::new();
        let delay = options.delay_cs();
        let hold = ((ANIMATION_FINAL_HOLD_S * 100.0) as u16).max(delay);
        let last_frame = scene.frames.len().saturating_sub(1);
        for (k, (row, text)) in scene.frames.iter().enumerate() {
            if let Some(r) = *row {
                // Extend the trajectory up to row r.
                let from = trail_end.map_or(0, |e| e + 1);
                let mut points: Vec<(f64, f64)> = trail_last_px.into_iter().collect();
                points.extend(
                    result
                        .trace
                        .get(from..=r)
                        .unwrap_or(&[])
                        .iter()
                        .filter_map(|t| layout.to_px(t.pose.position())),
                );
                if points.len() >= 2 {
                    raster::stroke_polyline(
                        &mut trail,
                        &points,
                        scene.colour,
                        PATH_WIDTH,
                        false,
                        clip,
                    );
                }
                trail_last_px = points.last().copied();
                trail_end = Some(r);
            }
            frame.data_mut().copy_from_slice(trail.data());
            if let Some(r) = *row {
                draw_moving_parts(&mut frame, &scene, r, options, clip);
            }
            if let Some(c) = &layout.caption {
                let caption = Text {
                    x: c.x,
                    y: c.y,
                    text: text.clone(),
                };
                raster::draw_text(&mut frame, &caption, layout.text_scale, false);
            }

            quantiser.map_pixels(frame.data(), Some((base.data(), &base_idx)), &mut cur);
            let (left, top, fw, fh, buffer, transparent) = if k == 0 {
                (0, 0, w16, h16, &cur, None)
            } else {
                let (l, t, fw, fh) =
                    changed_rect(&prev, &cur, usize::from(w16), transparent, &mut rect);
                (l, t, fw, fh, &rect, Some(transparent))
            };
            let gif_frame = gif::Frame {
                delay: if k == last_frame { hold } else { delay },
                dispose: gif::DisposalMethod::Keep,
                transparent,
                left,
                top,
                width: fw,
                height: fh,
                buffer: std::borrow::Cow::Borrowed(buffer),
                ..gif::Frame::default()
            };
            encoder.write_frame(&gif_frame).map_err(err)?;
            std::mem::swap(&mut prev, &mut cur);
        }
        encoder.into_inner().map_err(err)?;
    }
    Ok(out)
}

/// The part of `cur` that differs from `prev` (images `width` px wide), written into `buffer`
/// with unchanged pixels `transparent`: `(left, top, width, height)`; one transparent pixel at
/// the corner when nothing changed.
fn changed_rect(
    prev: &[u8],
    cur: &[u8],
    width: usize,
    transparent: u8,
    buffer: &mut Vec<u8>,
) -> (u16, u16, u16, u16) {
    buffer.clear();
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0usize, 0usize);
    for (y, (p, c)) in prev
        .chunks_exact(width)
        .zip(cur.chunks_exact(width))
        .enumerate()
    {
        if p == c {
            continue;
        }
        let first = p.iter().zip(c).position(|(a, b)| a != b).unwrap_or(0);
        let last = p.iter().zip(c).rposition(|(a, b)| a != b).unwrap_or(0);
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(y);
        y1 = y;
    }
    if x0 == usize::MAX {
        buffer.push(transparent);
        return (0, 0, 1, 1);
    }
    for y in y0..=y1 {
        let row = y * width;
        let (p, c) = (
            prev.get(row + x0..=row + x1).unwrap_or(&[]),
            cur.get(row + x0..=row + x1).unwrap_or(&[]),
        );
        buffer.extend(
            p.iter()
                .zip(c)
                .map(|(&a, &b)| if a == b { transparent } else { b }),
        );
    }
    (
        x0 as u16,
        y0 as u16,
        (x1 - x0 + 1) as u16,
        (y1 - y0 + 1) as u16,
    )
}

/// The parts of frame row `r` that move: predicted trajectory, local goal, moving obstacles,
/// robot.
fn draw_moving_parts(
    frame: &mut Pixmap,
    scene: &Scene<'_, '_>,
    r: usize,
    options: &AnimationOptions,
    clip: Option<&Mask>,
) {
    let (layout, result) = (&scene.layout, scene.result);
    let Some(row) = result.trace.get(r) else {
        return;
    };
    // The predicted trajectory chosen at the last recorded control call at or before t.
    let n = result
        .predicted
        .partition_point(|p| p.t_s <= row.t_s + 1e-9);
    if let Some(p) = n.checked_sub(1).and_then(|i| result.predicted.get(i)) {
        let mut points: Vec<(f64, f64)> = layout.to_px(row.pose.position()).into_iter().collect();
        points.extend(p.poses.iter().filter_map(|q| layout.to_px(q.position())));
        if points.len() >= 2 {
            raster::stroke_polyline(frame, &points, scene.faint, PREDICTED_WIDTH, false, clip);
        }
    }
    // The local goal.
    if let Some(at) = row
        .local_goal_index
        .and_then(|i| scene.global.as_ref()?.key_nodes.get(i).copied())
        && let Some((x, y)) = layout.to_px(at)
    {
        raster::draw_ring(frame, x, y, MARKER_COLOUR, clip);
    }
    // The moving obstacles.
    if let Some(positions) = result.obstacle_positions.get(r) {
        for (j, &p) in positions.iter().enumerate() {
            if let Some(o) = overlay::obstacle_mark(layout, &scene.figure.shape(j), p) {
                raster::draw_obstacle(frame, &o, clip);
            }
        }
    }
    // The robot.
    if let Some((x, y)) = layout.to_px(row.pose.position()) {
        let radius = options.robot_radius_m * layout.ppm;
        let radius = if radius.is_finite() {
            radius.clamp(MIN_ROBOT_RADIUS, 1.0e6)
        } else {
            MIN_ROBOT_RADIUS
        };
        fill_shape(frame, circle(x, y, radius), ROBOT_COLOUR, clip);
        let outline = line_stroke(OUTLINE_WIDTH, false);
        stroke_shape(frame, circle(x, y, radius), INK, &outline, clip);
        let yaw = row.pose.yaw;
        if yaw.is_finite() {
            let reach = radius + HEADING_REACH;
            let tip = (x + reach * yaw.cos(), y - reach * yaw.sin());
            let tick = line_stroke(HEADING_WIDTH, false);
            stroke_shape(frame, polyline(&[(x, y), tip], false), INK, &tick, clip);
        }
        // The last row of a run that collided: the cross of the still figure.
        if r + 1 == result.trace.len() && matches!(result.outcome, SimOutcome::Collision { .. }) {
            let cross = PointMark {
                shape: Shape::Cross,
                x,
                y,
                colour: scene.colour,
                label: None,
            };
            raster::draw_marks(frame, layout, &[cross], clip);
        }
    }
}

/// The pixel position at which `point_in_world` is drawn in the frames of
/// [`render_run_gif`]`(figure, run_index, options)` (x right, y down, from the image's top-left
/// corner), or `None` when the point is not finite or there is no such run.
pub fn animation_pixel_from_world(
    figure: &RunFigure<'_>,
    run_index: usize,
    options: &AnimationOptions,
    point_in_world: Point2,
) -> Option<(f64, f64)> {
    Scene::new(figure, run_index, options)
        .ok()?
        .layout
        .to_px(point_in_world)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_spread_evenly_and_keep_the_ends() {
        assert!(frame_rows(0, 10).is_empty());
        assert_eq!(frame_rows(3, 10), vec![0, 1, 2]);
        assert_eq!(frame_rows(5, 0), vec![4]);
        assert_eq!(frame_rows(5, 1), vec![4]);
        assert_eq!(frame_rows(11, 3), vec![0, 5, 10]);
        let rows = frame_rows(1001, 300);
        assert_eq!(rows.len(), 300);
        assert_eq!((rows[0], rows[299]), (0, 1000));
        assert!(rows.windows(2).all(|w| w[0] < w[1]));
        let rows = frame_rows(301, 300);
        assert_eq!(rows.len(), 300);
        assert!(rows.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(rows[299], 300);
    }

    #[test]
    fn auto_scale_keeps_gifs_near_400_px() {
        let g = |w, h| OccupancyGrid::new(w, h, 0.2, Point2::default()).unwrap();
        assert_eq!(auto_animation_pixels_per_cell(&g(20, 20)), 18.0);
        assert_eq!(auto_animation_pixels_per_cell(&g(5, 5)), 20.0);
        assert_eq!(auto_animation_pixels_per_cell(&g(100, 100)), 3.0);
        assert!((auto_animation_pixels_per_cell(&g(720, 100)) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn captions() {
        let row = TraceRow {
            t_s: 3.21,
            pose: safenav::Pose2::new(1.0, 1.0, 0.0),
            v_m_s: 0.4149,
            omega_rad_s: -0.1234,
            local_goal_index: None,
            clearance_m: 1.0,
            min_dynamic_distance_m: None,
            weight_mode: Some("heading-first".into()),
            recovery: None,
        };
        assert_eq!(
            caption(&row),
            "t = 3.2 s  v = 0.41 m/s  w = -0.12 rad/s  mode: heading-first"
        );
        let row = TraceRow {
            v_m_s: f64::NAN,
            omega_rad_s: -0.001,
            weight_mode: None,
            ..row
        };
        assert_eq!(
            caption(&row),
            "t = 3.2 s  v = - m/s  w = 0.00 rad/s  mode: -"
        );
    }

    #[test]
    fn delays() {
        let o = |fps| AnimationOptions {
            fps,
            ..AnimationOptions::default()
        };
        assert_eq!(o(10.0).delay_cs(), 10);
        assert_eq!(o(25.0).delay_cs(), 4);
        assert_eq!(o(1000.0).delay_cs(), 2);
        assert_eq!(o(0.0).delay_cs(), 10);
        assert_eq!(o(f64::NAN).delay_cs(), 10);
        assert_eq!(o(0.1).delay_cs(), 100);
    }
}
