//! Pictures of simulated runs: a [`RunFigure`] (the map, the true world's unmapped cells, the
//! global path, one or more driven runs, the moving obstacles) rendered as the final state of the
//! runs, like the paper's Fig. 10 ([`render_run_svg`], [`render_run_png`]), or animated
//! ([`render_run_gif`](crate::render_run_gif)).

use safenav::{ObstacleShape, OccupancyGrid, Point2, Pose2, SimOutcome, SimResult, World};

use super::error::RenderError;
use super::figure::{FigurePath, PlanFigure, Rgb};
use super::layout::{self, Layout, LayoutExtras, LegendItem, MarkSpec, Shape, Swatch};
use super::overlay::{self, ObstacleMark, Overlay, Sweep};
use super::raster;
use super::style::{
    GLOBAL_PATH_COLOUR, GLOBAL_PATH_WIDTH, OBSTACLE_COLOUR, RenderOptions, UNMAPPED_COLOUR,
};
use super::svg;

/// One simulated run to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct RunTrack<'a> {
    /// Name of the algorithm (the legend adds the outcome: "fusion (reached, 6.2 s)").
    pub label: String,
    /// The run.
    pub result: &'a SimResult,
    /// Colour of the driven trajectory; `None` takes the next colour of
    /// [`PALETTE`](crate::PALETTE) in turn.
    pub colour: Option<Rgb>,
}

impl<'a> RunTrack<'a> {
    /// A run in the next palette colour.
    pub fn new(label: impl Into<String>, result: &'a SimResult) -> Self {
        Self {
            label: label.into(),
            result,
            colour: None,
        }
    }
}

/// A picture of simulated runs in one world: plain data saying what to draw.
///
/// All positions are world coordinates in metres (REP-103, y up). Poses and points that are not
/// finite are skipped; everything is clipped at the map's edge.
///
/// - `grid` is the planner's map, drawn as in a [`PlanFigure`]. `truth` is the true world's grid
///   (it must have the map's size, resolution and origin, as [`simulate`](safenav::simulate)
///   requires; cells are matched by index): cells free on the map but blocked in the truth are
///   drawn in [`UNMAPPED_COLOUR`] and listed as "unmapped" in the legend.
/// - `global_path` is drawn dashed and thin (1.5 px), in its own colour or
///   [`GLOBAL_PATH_COLOUR`], whatever its `dashed` says, with its key nodes as circles. Its key
///   nodes are also the waypoints that a trace's `local_goal_index` counts: local goal index `i`
///   means `global_path.key_nodes[i]` (the animation highlights it).
/// - Each run is drawn as the polyline of its trace poses.
/// - `obstacle_shapes[j]` is the shape of moving obstacle `j`, index-aligned with each
///   [`SimResult::obstacle_positions`] row (take them from [`World::moving`], or call
///   [`RunFigure::set_world`]); an obstacle without a shape is drawn as a square one grid cell
///   wide.
///
/// ```
/// use safenav::{
///     ControlCommand, Controller, MovingObstacle, ObstacleShape, OccupancyGrid, Point2, Pose2,
///     RobotState, Sensed, SimConfig, World, simulate,
/// };
/// use safenav_io::{
///     AnimationOptions, FigurePath, RenderOptions, RunFigure, RunTrack, render_run_gif,
///     render_run_svg,
/// };
///
/// /// Drives straight ahead at 0.5 m/s.
/// struct Straight;
/// impl Controller for Straight {
///     fn control(&mut self, _: &RobotState, _: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
///         ControlCommand::new(0.5, 0.0)
///     }
/// }
///
/// let map = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
/// let square = ObstacleShape::cell_square(0.2);
/// let crossing = MovingObstacle::new(
///     square, Point2::new(2.0, 0.5), Point2::new(2.0, 3.5), 0.4, 0.0,
/// ).unwrap();
/// let world = World::new(map.clone(), vec![crossing]).unwrap();
/// let (start, goal) = (Pose2::new(0.5, 2.0, 0.0), Point2::new(3.5, 2.0));
/// let result = simulate(&world, &map, start, goal, &SimConfig::default(), &mut Straight).unwrap();
///
/// let mut figure = RunFigure::new(&map, start, goal);
/// figure.set_world(&world);
/// let mut global = FigurePath::new("global path", vec![start.position(), goal]);
/// global.key_nodes = vec![start.position(), goal];
/// figure.global_path = Some(global);
/// figure.runs.push(RunTrack::new("straight", &result));
/// let svg = render_run_svg(&figure, &RenderOptions::default());
/// assert!(svg.contains("straight ("));
/// let gif = render_run_gif(&figure, 0, &AnimationOptions::default()).unwrap();
/// assert!(gif.starts_with(b"GIF89a"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RunFigure<'a> {
    /// The planner's map.
    pub grid: &'a OccupancyGrid,
    /// The true world's grid, if it differs from the map.
    pub truth: Option<&'a OccupancyGrid>,
    /// Title written above the map.
    pub title: Option<String>,
    /// The global plan, with its key nodes.
    pub global_path: Option<FigurePath>,
    /// Start pose, drawn as a green disc labelled "start".
    pub start: Pose2,
    /// Goal position, drawn as a red star labelled "goal".
    pub goal: Point2,
    /// The runs, drawn in order (later ones on top).
    pub runs: Vec<RunTrack<'a>>,
    /// Shapes of the moving obstacles, index-aligned with the runs' obstacle positions.
    pub obstacle_shapes: Vec<ObstacleShape>,
}

impl<'a> RunFigure<'a> {
    /// A figure of `grid` with a start and a goal, and nothing else.
    pub fn new(grid: &'a OccupancyGrid, start: Pose2, goal: Point2) -> Self {
        Self {
            grid,
            truth: None,
            title: None,
            global_path: None,
            start,
            goal,
            runs: Vec::new(),
            obstacle_shapes: Vec::new(),
        }
    }

    /// Takes the true grid and the moving obstacles' shapes from the simulated `world`.
    pub fn set_world(&mut self, world: &'a World) {
        self.truth = Some(world.truth());
        self.obstacle_shapes = world.moving().iter().map(|o| o.shape).collect();
    }

    /// The shape of moving obstacle `index`: its own, or a square one grid cell wide.
    pub(crate) fn shape(&self, index: usize) -> ObstacleShape {
        self.obstacle_shapes
            .get(index)
            .copied()
            .unwrap_or_else(|| ObstacleShape::cell_square(self.grid.resolution_m()))
    }

    /// The truth, when it shows any unmapped cell.
    pub(crate) fn unmapped_truth(&self) -> Option<&'a OccupancyGrid> {
        self.truth.filter(|t| overlay::any_unmapped(self.grid, t))
    }

    /// The global path as drawn: dashed, in its colour or the default.
    pub(crate) fn drawn_global_path(&self) -> Option<FigurePath> {
        self.global_path.as_ref().map(|g| FigurePath {
            colour: Some(g.colour.unwrap_or(GLOBAL_PATH_COLOUR)),
            dashed: true,
            ..g.clone()
        })
    }

    /// The colour of each run's trajectory: its own, or the next palette colour in turn (the
    /// global path has a colour of its own, so it takes none of the palette's).
    pub(crate) fn run_colours(&self) -> Vec<Rgb> {
        let paths: Vec<FigurePath> = self
            .runs
            .iter()
            .map(|r| FigurePath {
                colour: r.colour,
                ..FigurePath::default()
            })
            .collect();
        layout::path_colours(&paths)
    }

    /// The legend label of run `run`: "fusion (reached, 6.2 s)".
    pub(crate) fn run_label(run: &RunTrack<'_>) -> String {
        format!("{} ({})", run.label, outcome_text(&run.result.outcome))
    }

    /// Whether any run recorded a moving obstacle's position.
    pub(crate) fn has_obstacles(&self) -> bool {
        self.runs.iter().any(|r| {
            r.result
                .obstacle_positions
                .iter()
                .any(|row| !row.is_empty())
        })
    }
}

/// How a run ended, for legends: "reached, 6.2 s", "collision at 4.1 s", "stuck at 12.0 s",
/// "timeout at 120.0 s", "aborted at 0.3 s".
pub fn outcome_text(outcome: &SimOutcome) -> String {
    let t = fixed(outcome.t_s(), 1);
    match outcome {
        SimOutcome::Reached { .. } => format!("reached, {t} s"),
        other => format!("{} at {t} s", other.name()),
    }
}

/// `v` with `decimals` decimals, "-" when not finite, never "-0.0".
pub(crate) fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "-".to_owned();
    }
    let s = format!("{v:.decimals$}");
    if s.starts_with('-')
        && s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// The centre positions of `trace`'s poses (non-finite ones are skipped when drawn).
pub(crate) fn trace_points(result: &SimResult) -> Vec<Point2> {
    result.trace.iter().map(|r| r.pose.position()).collect()
}

/// The last finite pose of a run's trace.
pub(crate) fn last_finite_position(result: &SimResult) -> Option<Point2> {
    result
        .trace
        .iter()
        .rev()
        .map(|r| r.pose.position())
        .find(|p| p.is_finite())
}

/// Legend rows for the unmapped cells and the moving obstacles, when there are any.
pub(crate) fn world_legend(figure: &RunFigure<'_>) -> Vec<LegendItem> {
    let mut items = Vec::new();
    if figure.has_obstacles() {
        items.push(LegendItem {
            label: "moving obstacle".into(),
            colour: OBSTACLE_COLOUR,
            swatch: Swatch::Patch,
        });
    }
    if figure.unmapped_truth().is_some() {
        items.push(LegendItem {
            label: "unmapped".into(),
            colour: UNMAPPED_COLOUR,
            swatch: Swatch::Patch,
        });
    }
    items
}

/// A run figure as a plan figure plus what the layout and the overlay add.
struct Still<'a> {
    plan: PlanFigure<'a>,
    layout: Layout,
    overlay: Overlay<'a>,
}

impl<'a> Still<'a> {
    fn new(figure: &RunFigure<'a>, options: &RenderOptions) -> Self {
        let mut plan = PlanFigure::new(figure.grid);
        plan.title = figure.title.clone();
        plan.start = Some(figure.start.position());
        plan.goal = Some(figure.goal);
        let mut extras = LayoutExtras::default();
        if let Some(global) = figure.drawn_global_path() {
            plan.paths.push(global);
            extras.path_widths.push(GLOBAL_PATH_WIDTH);
        }
        let colours = figure.run_colours();
        for (run, &colour) in figure.runs.iter().zip(&colours) {
            plan.paths.push(FigurePath {
                label: RunFigure::run_label(run),
                points: trace_points(run.result),
                colour: Some(colour),
                ..FigurePath::default()
            });
        }
        for (run, colour) in figure.runs.iter().zip(&colours) {
            if let SimOutcome::Collision { .. } = run.result.outcome
                && let Some(at) = last_finite_position(run.result)
            {
                extras.marks.push(MarkSpec {
                    shape: Shape::Cross,
                    at,
                    colour: *colour,
                    label: String::new(),
                });
            }
        }
        extras.legend = world_legend(figure);
        let layout = Layout::with_extras(&plan, options, &extras);
        let overlay = Overlay {
            truth: figure.unmapped_truth(),
            sweeps: sweeps(figure, &layout),
            obstacles: final_obstacles(figure, &layout),
        };
        Self {
            plan,
            layout,
            overlay,
        }
    }
}

/// The band each moving obstacle swept: its positions over the longest run (the obstacles move
/// with time alone, so the longest run covers the others), as a simplified pixel polyline as
/// wide as the obstacle.
fn sweeps(figure: &RunFigure<'_>, layout: &Layout) -> Vec<Sweep> {
    let Some(longest) = figure
        .runs
        .iter()
        .map(|r| &r.result.obstacle_positions)
        .reduce(|a, b| if b.len() > a.len() { b } else { a })
    else {
        return Vec::new();
    };
    let count = longest.iter().map(Vec::len).max().unwrap_or(0);
    (0..count)
        .filter_map(|j| {
            let shape = figure.shape(j);
            let points: Vec<(f64, f64)> = longest
                .iter()
                .filter_map(|row| row.get(j))
                .filter_map(|&p| layout.to_px(p))
                .collect();
            let points = overlay::simplify(&points);
            let (half, square) = overlay::obstacle_half_px(layout, &shape);
            (!points.is_empty()).then_some(Sweep {
                points,
                width: 2.0 * half,
                square,
            })
        })
        .collect()
}

/// Every moving obstacle where each run ended (identical ones once).
fn final_obstacles(figure: &RunFigure<'_>, layout: &Layout) -> Vec<ObstacleMark> {
    let mut out: Vec<ObstacleMark> = Vec::new();
    for run in &figure.runs {
        let Some(last) = run.result.obstacle_positions.last() else {
            continue;
        };
        for (j, &p) in last.iter().enumerate() {
            if let Some(m) = overlay::obstacle_mark(layout, &figure.shape(j), p)
                && !out.contains(&m)
            {
                out.push(m);
            }
        }
    }
    out
}

/// Renders the final state of the runs in `figure` as a standalone SVG document, like the paper's
/// Fig. 10: the map with its unmapped cells, the bands the moving obstacles swept (light red) and
/// where they were when each run ended (red squares or discs of their true size), the global path
/// (dashed, with key nodes), each run's driven trajectory in its colour with a legend entry that
/// names the outcome ("fusion (reached, 6.2 s)", "A*-DWA (collision at 4.1 s)"), a cross where a
/// run collided, start and goal.
///
/// Deterministic: the same figure and options give byte-identical output. Never fails.
pub fn render_run_svg(figure: &RunFigure<'_>, options: &RenderOptions) -> String {
    let still = Still::new(figure, options);
    svg::render_layout(&still.plan, &still.layout, &still.overlay)
}

/// Renders the same picture as [`render_run_svg`] as PNG bytes (8-bit RGB). Fails only when the
/// image would exceed [`MAX_IMAGE_PIXELS`](crate::MAX_IMAGE_PIXELS) or the encoder fails.
pub fn render_run_png(
    figure: &RunFigure<'_>,
    options: &RenderOptions,
) -> Result<Vec<u8>, RenderError> {
    let still = Still::new(figure, options);
    let pixmap = raster::draw(&still.plan, &still.layout, &still.overlay)?;
    raster::encode_pixmap(&pixmap)
}

#[cfg(test)]
mod tests {
    use super::*;
    use safenav::CollisionWith;

    #[test]
    fn outcome_texts() {
        assert_eq!(
            outcome_text(&SimOutcome::Reached { t_s: 6.24 }),
            "reached, 6.2 s"
        );
        assert_eq!(
            outcome_text(&SimOutcome::Collision {
                t_s: 4.06,
                with: CollisionWith::OutsideMap
            }),
            "collision at 4.1 s"
        );
        assert_eq!(
            outcome_text(&SimOutcome::Timeout { t_s: 120.0 }),
            "timeout at 120.0 s"
        );
    }

    #[test]
    fn fixed_never_prints_negative_zero() {
        assert_eq!(fixed(-0.001, 2), "0.00");
        assert_eq!(fixed(-0.12, 2), "-0.12");
        assert_eq!(fixed(f64::NAN, 1), "-");
        assert_eq!(fixed(3.26, 1), "3.3");
    }
}
