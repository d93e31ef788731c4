//! Pictures of simulated runs: the final-state SVG / PNG (Fig. 10 style) and the animated GIF,
//! on runs made by the real simulator.

use safenav::{
    Cell, CellState, ControlCommand, Controller, MovingObstacle, ObstacleShape, OccupancyGrid,
    Point2, Pose2, RobotState, Sensed, SimConfig, SimOutcome, SimResult, StepInfo, World, simulate,
    with_unmapped_obstacles, wrap_angle,
};
use safenav_io::{
    AnimationOptions, FigurePath, MARKER_COLOUR, OBSTACLE_COLOUR, PALETTE, ROBOT_COLOUR,
    RenderError, RenderOptions, Rgb, RunFigure, RunTrack, UNMAPPED_COLOUR,
    animation_pixel_from_world, render_run_gif, render_run_png, render_run_svg,
};

const RES: f64 = 0.2;
const ROBOT_RADIUS: f64 = 0.1;

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

/// The key nodes of the global path: start, one turn, goal.
fn waypoints() -> Vec<Point2> {
    vec![p(0.5, 0.5), p(3.0, 0.9), p(3.5, 3.5)]
}

/// Drives toward the waypoints in turn (index 1 first; index i is `waypoints()[i]`), reporting
/// the waypoint index, a mode label and a 1 s predicted trajectory.
struct Follower {
    waypoints: Vec<Point2>,
    next: usize,
}

impl Controller for Follower {
    fn control(&mut self, state: &RobotState, sensed: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
        let pose = state.pose;
        while self.next + 1 < self.waypoints.len()
            && self.waypoints[self.next].distance(pose.position()) < 0.15
        {
            self.next += 1;
        }
        let target = self.waypoints[self.next];
        let bearing = (target.y - pose.y).atan2(target.x - pose.x);
        let e = wrap_angle(bearing - pose.yaw);
        let w = (2.0 * e).clamp(-0.3, 0.3);
        let v = 0.5 * e.cos().max(0.0).powi(8);
        let mut predicted = Vec::new();
        let mut q = pose;
        for _ in 0..10 {
            q = Pose2::new(
                q.x + v * 0.1 * q.yaw.cos(),
                q.y + v * 0.1 * q.yaw.sin(),
                q.yaw + w * 0.1,
            );
            predicted.push(q);
        }
        let near = sensed
            .moving
            .iter()
            .any(|o| o.shape.distance_to_point_m(o.position, pose.position()) < 0.8);
        ControlCommand {
            v_m_s: v,
            omega_rad_s: w,
            info: StepInfo {
                local_goal_index: Some(self.next),
                weight_mode: Some(
                    if near {
                        "obstacle-first"
                    } else {
                        "heading-first"
                    }
                    .into(),
                ),
                predicted,
                ..StepInfo::default()
            },
        }
    }
}

/// Straight ahead at 0.5 m/s.
struct Straight;

impl Controller for Straight {
    fn control(&mut self, _: &RobotState, _: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
        ControlCommand::new(0.5, 0.0)
    }
}

/// 20 x 20 cells of 0.2 m: a mapped block top left; the truth adds an unmapped wall at
/// x = 2.8..3.0 m, y = 1.6..2.6 m; one cell-sized square moves up and down at x = 1.8 m.
struct Setup {
    map: OccupancyGrid,
    world: World,
    follow: SimResult,
    crash: SimResult,
}

fn setup() -> Setup {
    let mut map = OccupancyGrid::new(20, 20, RES, p(0.0, 0.0)).unwrap();
    for y in 14..17 {
        for x in 4..8 {
            map.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
    }
    let wall: Vec<Cell> = (8..13).map(|y| Cell::new(14, y)).collect();
    let truth = with_unmapped_obstacles(&map, &wall).unwrap();
    let obstacle = MovingObstacle::new(
        ObstacleShape::cell_square(RES),
        p(1.8, 1.5),
        p(1.8, 3.4),
        0.3,
        0.0,
    )
    .unwrap();
    let world = World::new(truth, vec![obstacle]).unwrap();
    let config = SimConfig {
        robot_radius_m: ROBOT_RADIUS,
        max_time_s: 30.0,
        ..SimConfig::default()
    };
    let mut follower = Follower {
        waypoints: waypoints(),
        next: 1,
    };
    let follow = simulate(
        &world,
        &map,
        Pose2::new(0.5, 0.5, 0.0),
        p(3.5, 3.5),
        &config,
        &mut follower,
    )
    .unwrap();
    let crash = simulate(
        &world,
        &map,
        Pose2::new(0.5, 1.9, 0.0),
        p(3.5, 3.5),
        &config,
        &mut Straight,
    )
    .unwrap();
    Setup {
        map,
        world,
        follow,
        crash,
    }
}

fn figure<'a>(s: &'a Setup, runs: Vec<RunTrack<'a>>) -> RunFigure<'a> {
    let mut f = RunFigure::new(&s.map, Pose2::new(0.5, 0.5, 0.0), p(3.5, 3.5));
    f.set_world(&s.world);
    f.title = Some("fusion vs straight".into());
    let mut global = FigurePath::new("global path", waypoints());
    global.key_nodes = waypoints();
    f.global_path = Some(global);
    f.runs = runs;
    f
}

fn both(s: &Setup) -> RunFigure<'_> {
    figure(
        s,
        vec![
            RunTrack::new("fusion", &s.follow),
            RunTrack::new("straight", &s.crash),
        ],
    )
}

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("SVG is not well-formed: {e}"))
}

fn texts(doc: &roxmltree::Document<'_>) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::to_owned))
        .collect()
}

fn class_count(doc: &roxmltree::Document<'_>, class: &str) -> usize {
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .count()
}

fn rgb(px: [u8; 4]) -> Rgb {
    Rgb(px[0], px[1], px[2])
}

/// A decoded GIF: screen size, loop setting, each frame's rectangle and the composited RGBA
/// canvas after each frame.
struct Gif {
    width: usize,
    height: usize,
    repeat: gif::Repeat,
    rects: Vec<(u16, u16, u16, u16)>,
    canvases: Vec<Vec<u8>>,
}

impl Gif {
    fn pixel(&self, frame: usize, (x, y): (f64, f64)) -> Rgb {
        let i = (y as usize * self.width + x as usize) * 4;
        let c = &self.canvases[frame];
        Rgb(c[i], c[i + 1], c[i + 2])
    }
}

fn decode_gif(bytes: &[u8]) -> Gif {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut d = options.read_info(bytes).expect("GIF header decodes");
    let (width, height) = (usize::from(d.width()), usize::from(d.height()));
    let repeat = d.repeat();
    let mut canvas = vec![0u8; width * height * 4];
    let (mut rects, mut canvases) = (Vec::new(), Vec::new());
    while let Some(f) = d.read_next_frame().expect("GIF frame decodes") {
        assert_eq!(f.dispose, gif::DisposalMethod::Keep);
        let (l, t, w, h) = (
            usize::from(f.left),
            usize::from(f.top),
            usize::from(f.width),
            usize::from(f.height),
        );
        assert!(
            l + w <= width && t + h <= height,
            "frame outside the screen"
        );
        for y in 0..h {
            for x in 0..w {
                let s = (y * w + x) * 4;
                if f.buffer[s + 3] != 0 {
                    let o = ((t + y) * width + l + x) * 4;
                    canvas[o..o + 4].copy_from_slice(&f.buffer[s..s + 4]);
                }
            }
        }
        rects.push((f.left, f.top, f.width, f.height));
        canvases.push(canvas.clone());
    }
    Gif {
        width,
        height,
        repeat,
        rects,
        canvases,
    }
}

fn anim(max_frames: usize) -> AnimationOptions {
    AnimationOptions {
        max_frames,
        robot_radius_m: ROBOT_RADIUS,
        ..AnimationOptions::default()
    }
}

#[test]
fn the_runs_end_as_the_test_needs() {
    let s = setup();
    assert!(s.follow.outcome.is_reached(), "{:?}", s.follow.outcome);
    // The straight run hits the unmapped wall: its disc touches x = 2.8 m at t = 4.4 s.
    match s.crash.outcome {
        SimOutcome::Collision { t_s, with } => {
            assert!((t_s - 4.4).abs() < 1e-6, "{t_s}");
            assert_eq!(
                with,
                safenav::CollisionWith::Static {
                    cell: Cell::new(14, 9)
                }
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(s.follow.obstacle_positions.len(), s.follow.trace.len());
    assert!(!s.follow.predicted.is_empty());
}

#[test]
fn svg_parses_and_names_runs_with_their_outcomes() {
    let s = setup();
    let f = both(&s);
    let svg = render_run_svg(&f, &RenderOptions::default());
    let doc = parse(&svg);
    let texts = texts(&doc);
    let reached = format!("fusion (reached, {:.1} s)", s.follow.outcome.t_s());
    let crashed = format!("straight (collision at {:.1} s)", s.crash.outcome.t_s());
    for label in [
        reached.as_str(),
        crashed.as_str(),
        "global path",
        "moving obstacle",
        "unmapped",
        "start",
        "goal",
        "fusion vs straight",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "missing {label:?} in {texts:?}"
        );
    }
    // Global path and two trajectories; three key nodes; one collision cross.
    assert_eq!(class_count(&doc, "path"), 3);
    assert_eq!(class_count(&doc, "key-node"), 3);
    assert_eq!(class_count(&doc, "collision"), 1);
    assert_eq!(class_count(&doc, "unmapped"), 1);
    assert_eq!(class_count(&doc, "sweep"), 1);
    // Where each run ended: two different times, so two positions of the one obstacle.
    assert_eq!(class_count(&doc, "moving-obstacle"), 2);
    let global = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("path"))
        .unwrap();
    assert_eq!(global.attribute("stroke-dasharray"), Some("8 5"));
    assert_eq!(global.attribute("stroke-width"), Some("1.5"));
    // The sweep collapses the back-and-forth motion onto its turning points.
    let sweep = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("sweep"))
        .unwrap();
    assert!(sweep.attribute("points").unwrap().split(' ').count() <= 4);
    assert_eq!(svg, render_run_svg(&f, &RenderOptions::default()));
}

#[test]
fn png_decodes_with_the_svg_size_and_colours() {
    let s = setup();
    let f = both(&s);
    let o = RenderOptions::default();
    let png = render_run_png(&f, &o).unwrap();
    assert_eq!(png, render_run_png(&f, &o).unwrap());
    let img = image::load_from_memory(&png).unwrap().to_rgba8();
    let svg = render_run_svg(&f, &o);
    let doc = parse(&svg);
    let root = doc.root_element();
    assert_eq!(
        root.attribute("width"),
        Some(img.width().to_string().as_str())
    );
    assert_eq!(
        root.attribute("height"),
        Some(img.height().to_string().as_str())
    );
    // An unmapped cell (14, 12) and the obstacle where the crash run ended, read from the SVG.
    let rect = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("moving-obstacle"))
        .unwrap();
    let num =
        |n: roxmltree::Node<'_, '_>, a: &str| -> f64 { n.attribute(a).unwrap().parse().unwrap() };
    let (cx, cy) = (
        num(rect, "x") + num(rect, "width") / 2.0,
        num(rect, "y") + num(rect, "height") / 2.0,
    );
    assert_eq!(rgb(img.get_pixel(cx as u32, cy as u32).0), OBSTACLE_COLOUR);
    // Cell (14, 12): map_x + 14.5 cells, map_y + (20 - 12.5) cells at 40 px per cell.
    let frame = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("free"))
        .unwrap();
    let (mx, my) = (num(frame, "x"), num(frame, "y"));
    let px = img
        .get_pixel((mx + 14.5 * 40.0) as u32, (my + 7.5 * 40.0) as u32)
        .0;
    assert_eq!(rgb(px), UNMAPPED_COLOUR);
}

#[test]
fn gif_has_one_frame_per_row_loops_and_shows_the_robot() {
    let s = setup();
    let f = both(&s);
    let o = anim(10_000);
    let bytes = render_run_gif(&f, 0, &o).unwrap();
    let g = decode_gif(&bytes);
    let n = s.follow.trace.len();
    assert_eq!(g.canvases.len(), n);
    assert_eq!(g.repeat, gif::Repeat::Infinite);
    assert!(g.width <= 400, "GIF is {} px wide", g.width);
    assert_eq!(g.rects[0], (0, 0, g.width as u16, g.height as u16));
    // Later frames store only what changed.
    assert!(
        g.rects[1..]
            .iter()
            .all(|r| usize::from(r.2) * usize::from(r.3) < g.width * g.height)
    );
    for k in [0, n / 3, n / 2, n - 1] {
        let pose = s.follow.trace[k].pose;
        // Half a radius behind the centre (the heading tick points forward).
        let behind = p(
            pose.x - 0.5 * ROBOT_RADIUS * pose.yaw.cos(),
            pose.y - 0.5 * ROBOT_RADIUS * pose.yaw.sin(),
        );
        let at = animation_pixel_from_world(&f, 0, &o, behind).unwrap();
        assert_eq!(g.pixel(k, at), ROBOT_COLOUR, "frame {k}");
        // The moving obstacle is drawn where it was at that row.
        let centre = s.follow.obstacle_positions[k][0];
        let at = animation_pixel_from_world(&f, 0, &o, centre).unwrap();
        assert_eq!(g.pixel(k, at), OBSTACLE_COLOUR, "frame {k}");
    }
    // The current local goal is ringed: waypoint 1 while heading for it, then waypoint 2.
    let ringed = |k: usize, i: usize| {
        let (x, y) = animation_pixel_from_world(&f, 0, &o, waypoints()[i]).unwrap();
        (-1..=1).any(|d: i32| g.pixel(k, (x + 8.0, y + f64::from(d))) == MARKER_COLOUR)
    };
    let first = s.follow.trace[0].local_goal_index;
    assert_eq!(first, Some(1));
    assert!(ringed(0, 1) && !ringed(0, 2));
    assert!(ringed(n - 1, 2) && !ringed(n - 1, 1));
    assert_eq!(bytes, render_run_gif(&f, 0, &o).unwrap());
}

#[test]
fn gif_subsamples_to_max_frames_keeping_the_last_row() {
    let s = setup();
    let f = both(&s);
    let o = anim(7);
    let g = decode_gif(&render_run_gif(&f, 1, &o).unwrap());
    assert_eq!(g.canvases.len(), 7.min(s.crash.trace.len()));
    let last = s.crash.trace.last().unwrap().pose;
    let behind = p(
        last.x - 0.05 * last.yaw.cos(),
        last.y - 0.05 * last.yaw.sin(),
    );
    let at = animation_pixel_from_world(&f, 1, &o, behind).unwrap();
    assert_eq!(g.pixel(6, at), ROBOT_COLOUR);
    // The run collided: its last frame marks the contact with a cross in the run's colour (the
    // second palette colour, as in the still figure).
    let centre = animation_pixel_from_world(&f, 1, &o, last.position()).unwrap();
    assert_eq!(g.pixel(6, centre), PALETTE[1]);
    // The default keeps at most 300 frames.
    let g = decode_gif(&render_run_gif(&f, 0, &AnimationOptions::default()).unwrap());
    assert_eq!(g.canvases.len(), s.follow.trace.len().min(300));
}

#[test]
fn gif_of_a_missing_run_is_an_error() {
    let s = setup();
    let f = both(&s);
    assert_eq!(
        render_run_gif(&f, 2, &anim(10)),
        Err(RenderError::NoSuchRun { index: 2, runs: 2 })
    );
    assert_eq!(
        animation_pixel_from_world(&f, 2, &anim(10), p(1.0, 1.0)),
        None
    );
}

/// A copy of `r` with its trace (and the positions recorded with it) cut to `n` rows.
fn truncated(r: &SimResult, n: usize) -> SimResult {
    let mut r = r.clone();
    r.trace.truncate(n);
    r.obstacle_positions.truncate(n);
    r
}

#[test]
fn empty_and_one_row_traces_are_drawn() {
    let s = setup();
    for n in [0, 1] {
        let r = truncated(&s.follow, n);
        let f = figure(&s, vec![RunTrack::new("fusion", &r)]);
        let svg = render_run_svg(&f, &RenderOptions::default());
        parse(&svg);
        image::load_from_memory(&render_run_png(&f, &RenderOptions::default()).unwrap()).unwrap();
        let g = decode_gif(&render_run_gif(&f, 0, &anim(300)).unwrap());
        assert_eq!(g.canvases.len(), 1, "{n} rows");
        assert_eq!(g.repeat, gif::Repeat::Infinite);
    }
    // No runs at all: the still is the map.
    let f = figure(&s, vec![]);
    parse(&render_run_svg(&f, &RenderOptions::default()));
    render_run_png(&f, &RenderOptions::default()).unwrap();
}

#[test]
fn nan_poses_and_positions_are_skipped() {
    let s = setup();
    let mut r = s.follow.clone();
    let n = r.trace.len();
    for k in (0..n).step_by(3) {
        r.trace[k].pose = Pose2::new(f64::NAN, 1.0, f64::NAN);
        r.trace[k].v_m_s = f64::NAN;
        r.obstacle_positions[k][0] = p(f64::INFINITY, f64::NAN);
    }
    r.trace[1].pose.yaw = f64::NAN;
    for t in &mut r.predicted {
        t.poses[0] = Pose2::new(f64::NAN, f64::NAN, 0.0);
    }
    r.obstacle_positions.truncate(n / 2);
    let mut f = figure(&s, vec![RunTrack::new("fusion", &r)]);
    // A shape missing for the obstacle is drawn as one cell.
    f.obstacle_shapes.clear();
    parse(&render_run_svg(&f, &RenderOptions::default()));
    image::load_from_memory(&render_run_png(&f, &RenderOptions::default()).unwrap()).unwrap();
    let g = decode_gif(&render_run_gif(&f, 0, &anim(10_000)).unwrap());
    assert_eq!(g.canvases.len(), n);
}

#[test]
fn disc_obstacles_and_explicit_colours() {
    let s = setup();
    let mut f = both(&s);
    f.obstacle_shapes = vec![ObstacleShape::Disc { radius_m: 0.15 }];
    f.runs[0].colour = Some(Rgb(0, 0, 255));
    let svg = render_run_svg(&f, &RenderOptions::default());
    let doc = parse(&svg);
    let discs = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("class") == Some("moving-obstacle"))
        .count();
    assert_eq!(discs, 2);
    // r = 0.15 m at 40 px per 0.2 m cell.
    assert!(svg.contains(r#"class="moving-obstacle" cx="#) && svg.contains(r#"r="30""#));
    assert!(svg.contains(r##"stroke="#0000ff""##));
    let g = decode_gif(&render_run_gif(&f, 0, &anim(5)).unwrap());
    assert_eq!(g.canvases.len(), 5);
}
