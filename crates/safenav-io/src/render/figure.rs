//! The figure description: plain data saying what to draw (a grid, paths, start, goal, markers).

use safenav::{OccupancyGrid, Point2};

/// An sRGB colour, 8 bits per channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// The colour as a lower-case `#rrggbb` string (as written in SVG).
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// One picture of a plan: a grid with paths, start, goal and labelled markers drawn on it.
///
/// All positions are world coordinates in metres (REP-103, y up). Points that are not finite are
/// skipped when drawing; points outside the map are clipped at the map's edge.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFigure<'a> {
    /// The map drawn underneath: free cells white, occupied near-black, unknown mid grey.
    pub grid: &'a OccupancyGrid,
    /// Title written above the map.
    pub title: Option<String>,
    /// Paths, drawn in order (later paths on top), each listed in the legend.
    pub paths: Vec<FigurePath>,
    /// Start position (m), drawn as a green disc labelled "start".
    pub start: Option<Point2>,
    /// Goal position (m), drawn as a red star labelled "goal".
    pub goal: Option<Point2>,
    /// Extra labelled points (local goals, collision sites, ...), drawn as diamonds.
    pub markers: Vec<FigureMarker>,
}

impl<'a> PlanFigure<'a> {
    /// A figure of `grid` alone: no title, paths, start, goal or markers.
    pub fn new(grid: &'a OccupancyGrid) -> Self {
        Self {
            grid,
            title: None,
            paths: Vec::new(),
            start: None,
            goal: None,
            markers: Vec::new(),
        }
    }
}

/// A path drawn as a polyline, with optional key nodes (e.g. key turning nodes) marked on it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FigurePath {
    /// Name shown in the legend.
    pub label: String,
    /// Polyline vertices (m).
    pub points: Vec<Point2>,
    /// Points drawn as hollow circles in the path's colour (may be empty).
    pub key_nodes: Vec<Point2>,
    /// Colour; `None` takes the next colour of the fixed palette ([`PALETTE`](crate::PALETTE)).
    pub colour: Option<Rgb>,
    /// Draw the line dashed (e.g. a planned path under a driven trajectory).
    pub dashed: bool,
}

impl FigurePath {
    /// A solid path in the next palette colour, without key nodes.
    pub fn new(label: impl Into<String>, points: Vec<Point2>) -> Self {
        Self {
            label: label.into(),
            points,
            ..Self::default()
        }
    }
}

/// An extra labelled point.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureMarker {
    /// Text written next to the point (may be empty).
    pub label: String,
    /// Position (m).
    pub at: Point2,
    /// Colour; `None` is [`MARKER_COLOUR`](crate::MARKER_COLOUR).
    pub colour: Option<Rgb>,
}

impl FigureMarker {
    /// A marker in the default marker colour.
    pub fn new(label: impl Into<String>, at: Point2) -> Self {
        Self {
            label: label.into(),
            at,
            colour: None,
        }
    }
}
