//! The benchmark figures in the paper's layout: one panel per algorithm, side by side, as SVG and
//! PNG. Planned paths use the renderer's own panels ([`render_panels_svg`]); simulated runs are
//! [`RunFigure`]s (final state, like Fig. 10) composed into panels here.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};
use image::{GenericImage, ImageFormat, RgbImage};
use safenav::Point2;
use safenav_io::{
    FigurePath, PlanFigure, RenderOptions, RunFigure, RunOutput, RunTrack, Scenario,
    render_panels_png, render_panels_svg, render_run_png, render_run_svg,
};

use super::algorithms::Algorithm;

/// Panels per row: a 2 x 2 grid for four (Fig. 5), one row otherwise.
fn columns(panels: usize) -> usize {
    if panels == 4 { 2 } else { panels.max(1) }
}

fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    crate::output::write_output(path, bytes)
}

/// Writes `<stem>.svg` and `<stem>.png` in `dir`: one panel per planned path of `scenario`.
pub fn plan_panels(
    dir: &Path,
    stem: &str,
    scenario: &Scenario,
    title: &str,
    paths: &[(Algorithm, &[Point2])],
) -> Result<Vec<PathBuf>> {
    let figures: Vec<PlanFigure<'_>> = paths
        .iter()
        .map(|(algorithm, points)| {
            let mut f = PlanFigure::new(&scenario.map.grid);
            f.title = Some(format!("{title}: {}", algorithm.label()));
            f.start = Some(scenario.start.position());
            f.goal = Some(scenario.goal);
            let mut p = FigurePath::new(algorithm.label(), points.to_vec());
            if algorithm.has_key_nodes() {
                p.key_nodes = points.to_vec();
            }
            f.paths.push(p);
            f
        })
        .collect();
    if figures.is_empty() {
        return Ok(Vec::new());
    }
    let options = RenderOptions::default();
    let cols = columns(figures.len());
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    write(&svg, render_panels_svg(&figures, cols, &options).as_bytes())?;
    write(&png, &render_panels_png(&figures, cols, &options)?)?;
    Ok(vec![svg, png])
}

/// Writes `<stem>.svg` and `<stem>.png` in `dir`: one panel per simulated run, each with its
/// global path (dashed, key nodes), the driven track and the moving obstacles.
pub fn run_panels(
    dir: &Path,
    stem: &str,
    scenario: &Scenario,
    title: &str,
    runs: &[(Algorithm, &RunOutput)],
) -> Result<Vec<PathBuf>> {
    let figures: Vec<RunFigure<'_>> = runs
        .iter()
        .map(|(algorithm, out)| {
            let mut f = RunFigure::new(&scenario.map.grid, scenario.start, scenario.goal);
            f.set_world(&out.prepared.world);
            f.title = Some(format!("{title}: {}", algorithm.label()));
            if out.waypoints.len() > 2 {
                let mut p = FigurePath::new("global path", out.waypoints.clone());
                p.key_nodes = out.waypoints.clone();
                p.dashed = true;
                f.global_path = Some(p);
            }
            f.runs.push(RunTrack::new(algorithm.label(), &out.result));
            f
        })
        .collect();
    if figures.is_empty() {
        return Ok(Vec::new());
    }
    let options = RenderOptions::default();
    let cols = columns(figures.len());
    let svgs: Vec<String> = figures
        .iter()
        .map(|f| render_run_svg(f, &options))
        .collect();
    let pngs = figures
        .iter()
        .map(|f| render_run_png(f, &options))
        .collect::<Result<Vec<_>, _>>()?;
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    write(&svg, compose_svg(&svgs, cols)?.as_bytes())?;
    write(&png, &compose_png(&pngs, cols)?)?;
    Ok(vec![svg, png])
}

/// The numeric value of attribute `name` in the root `<svg ...>` tag of `doc`.
fn root_attr(doc: &str, name: &str) -> Option<f64> {
    let start = doc.find("<svg")?;
    let tag = &doc[start..start + doc[start..].find('>')?];
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    tag[at..].split('"').next()?.parse().ok()
}

/// Row-major panel positions for sizes `sizes` in `cols` columns, and the total size.
fn grid_layout(sizes: &[(f64, f64)], cols: usize) -> (Vec<(f64, f64)>, f64, f64) {
    let mut positions = Vec::with_capacity(sizes.len());
    let (mut y, mut total_w, mut total_h) = (0.0f64, 0.0f64, 0.0f64);
    for row in sizes.chunks(cols) {
        let mut x = 0.0;
        let row_h = row.iter().map(|s| s.1).fold(0.0, f64::max);
        for &(w, _) in row {
            positions.push((x, y));
            x += w;
        }
        total_w = total_w.max(x);
        y += row_h;
        total_h = y;
    }
    (positions, total_w, total_h)
}

/// Nests standalone SVG documents as panels of one document.
fn compose_svg(docs: &[String], cols: usize) -> Result<String> {
    let sizes = docs
        .iter()
        .map(|d| {
            root_attr(d, "width")
                .zip(root_attr(d, "height"))
                .ok_or_else(|| anyhow!("a run figure SVG has no width/height"))
        })
        .collect::<Result<Vec<_>>>()?;
    let (positions, w, h) = grid_layout(&sizes, cols);
    let mut out = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
         xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\">\n"
    );
    for (doc, (x, y)) in docs.iter().zip(positions) {
        let body = &doc[doc.find("<svg").unwrap_or(0)..];
        out += &body.replacen("<svg", &format!("<svg x=\"{x}\" y=\"{y}\""), 1);
        out.push('\n');
    }
    out += "</svg>\n";
    Ok(out)
}

/// Pastes PNG images as panels of one PNG.
fn compose_png(pngs: &[Vec<u8>], cols: usize) -> Result<Vec<u8>> {
    let images = pngs
        .iter()
        .map(|b| Ok(image::load_from_memory(b)?.to_rgb8()))
        .collect::<Result<Vec<RgbImage>>>()?;
    let sizes: Vec<(f64, f64)> = images
        .iter()
        .map(|i| (f64::from(i.width()), f64::from(i.height())))
        .collect();
    let (positions, w, h) = grid_layout(&sizes, cols);
    let mut canvas = RgbImage::from_pixel(w as u32, h as u32, image::Rgb([255, 255, 255]));
    for (img, (x, y)) in images.iter().zip(positions) {
        canvas.copy_from(img, x as u32, y as u32)?;
    }
    let mut bytes = Vec::new();
    canvas.write_to(&mut Cursor::new(&mut bytes), ImageFormat::Png)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_are_laid_out_row_major() {
        let (pos, w, h) = grid_layout(&[(10.0, 5.0), (20.0, 8.0), (10.0, 4.0)], 2);
        assert_eq!(pos, vec![(0.0, 0.0), (10.0, 0.0), (0.0, 8.0)]);
        assert_eq!((w, h), (30.0, 12.0));
    }

    #[test]
    fn root_attributes_are_read() {
        let doc = "<?xml version=\"1.0\"?>\n<svg a=\"b\" width=\"640\" height=\"480.5\">";
        assert_eq!(root_attr(doc, "width"), Some(640.0));
        assert_eq!(root_attr(doc, "height"), Some(480.5));
    }
}
