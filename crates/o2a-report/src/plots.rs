//! Figures through plotters, as PNG and SVG, with an embedded DejaVu Sans
//! (from Debian's fonts-dejavu-core; licence in `fonts/DejaVu-LICENSE.txt`)
//! so that no system font library is needed.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::ReportError;

static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn fonts() {
    REGISTER.call_once(|| {
        // The font is embedded and valid; registration only fails on a bad font.
        let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn perr(path: &Path) -> impl Fn(String) -> ReportError + '_ {
    move |message| ReportError::Plot {
        path: path.to_path_buf(),
        message,
    }
}

/// Draws `$draw(area, $arg)` into `<stem>.png` and `<stem>.svg`.
macro_rules! png_and_svg {
    ($stem:expr, $size:expr, $draw:ident, $arg:expr) => {{
        fonts();
        let png = $stem.with_extension("png");
        let svg = $stem.with_extension("svg");
        $draw(BitMapBackend::new(&png, $size).into_drawing_area(), $arg).map_err(perr(&png))?;
        $draw(SVGBackend::new(&svg, $size).into_drawing_area(), $arg).map_err(perr(&svg))?;
        Ok::<_, ReportError>(vec![png, svg])
    }};
}

/// The legend box every figure uses.
macro_rules! legend {
    ($chart:expr, $size:expr) => {
        $chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", $size))
    };
}

/// Palette for methods / classes.
pub const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Grouped bars with error bars (Fig 4.7): `groups` are x positions (domain
/// shifts), each with one (mean, std) per series (methods).
pub struct Bars<'a> {
    pub title: &'a str,
    pub y_label: &'a str,
    pub groups: &'a [String],
    pub series: &'a [String],
    /// `values[series][group]`, `None` where not run.
    pub values: &'a [Vec<Option<(f64, f64)>>],
}

fn draw_bars<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    b: &Bars,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let (lo, hi) = b
        .values
        .iter()
        .flatten()
        .flatten()
        .fold((0.0f64, 1.0f64), |(lo, hi), (m, s)| {
            (lo.min(m - s), hi.max(m + s))
        });
    let ng = b.groups.len().max(1);
    let ns = b.series.len().max(1);
    let mut chart = ChartBuilder::on(&area)
        .caption(b.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..ng as f64, (lo - 0.05)..(hi + 0.05))
        .map_err(|e| e.to_string())?;
    let groups = b.groups.to_vec();
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .disable_x_mesh()
        .x_labels(ng * 2 + 1)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (x - i as f64 - 0.5).abs() < 0.26 {
                groups.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc(b.y_label)
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| e.to_string())?;
    let w = 0.8 / ns as f64;
    for (si, name) in b.series.iter().enumerate() {
        let c = COLOURS[si % COLOURS.len()];
        let mut rects = vec![];
        let mut errs = vec![];
        for (gi, v) in b.values[si].iter().enumerate() {
            if let Some((m, s)) = v {
                let x0 = gi as f64 + 0.1 + si as f64 * w;
                rects.push(Rectangle::new([(x0, 0.0), (x0 + w * 0.9, *m)], c.filled()));
                let xc = x0 + w * 0.45;
                errs.push(PathElement::new(
                    vec![(xc, m - s), (xc, m + s)],
                    BLACK.stroke_width(2),
                ));
            }
        }
        chart
            .draw_series(rects)
            .map_err(|e| e.to_string())?
            .label(name.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 12, y + 6)], c.filled()));
        chart.draw_series(errs).map_err(|e| e.to_string())?;
    }
    legend!(chart, 14)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    area.present().map_err(|e| e.to_string())
}

/// Writes `<stem>.png` and `<stem>.svg`.
pub fn bars(stem: &Path, b: &Bars) -> Result<Vec<PathBuf>, ReportError> {
    // 900 px, or 80 per group where more groups would crowd their labels.
    let width = (80 * b.groups.len() as u32).max(900);
    png_and_svg!(stem, (width, 520), draw_bars, b)
}

/// A trajectory map (Figs 4.10–4.17): every episode's path; the top-5 by
/// reward in red, the rest in blue; the goal as a square.
pub struct TrajectoryMap<'a> {
    pub title: &'a str,
    /// (reward, path) per episode.
    pub paths: &'a [(f64, Vec<(f64, f64)>)],
    pub goal: Option<(f64, f64)>,
    /// (x0, x1, y0, y1) to draw; `None`: the paths' and goal's extent.
    pub bounds: Option<(f64, f64, f64, f64)>,
}

impl TrajectoryMap<'_> {
    /// The extent of the paths and the goal (`None` when there are none).
    pub fn extent(&self) -> Option<(f64, f64, f64, f64)> {
        let pts = self
            .paths
            .iter()
            .flat_map(|(_, p)| p.iter().copied())
            .chain(self.goal);
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        (x0 <= x1).then_some((x0, x1, y0, y1))
    }
}

fn draw_map<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    m: &TrajectoryMap,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let (x0, x1, y0, y1) = m
        .bounds
        .or_else(|| m.extent())
        .unwrap_or((-1.0, 1.0, -1.0, 1.0));
    let pad = 0.1 * ((x1 - x0).max(y1 - y0)).max(0.1);
    let mut chart = ChartBuilder::on(&area)
        .caption(m.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d((x0 - pad)..(x1 + pad), (y0 - pad)..(y1 + pad))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .x_desc("x")
        .y_desc("y")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| e.to_string())?;
    let mut order: Vec<usize> = (0..m.paths.len()).collect();
    order.sort_by(|&a, &b| m.paths[b].0.total_cmp(&m.paths[a].0));
    let top: Vec<usize> = order.iter().take(5).copied().collect();
    let blue = RGBColor(40, 80, 220);
    let red = RGBColor(220, 30, 30);
    let mut first_blue = true;
    for (i, (_, p)) in m.paths.iter().enumerate() {
        if top.contains(&i) {
            continue;
        }
        let s = chart
            .draw_series(LineSeries::new(
                p.iter().copied(),
                blue.mix(0.6).stroke_width(1),
            ))
            .map_err(|e| e.to_string())?;
        if first_blue {
            s.label("other episodes")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], blue));
            first_blue = false;
        }
    }
    for (k, &i) in top.iter().enumerate() {
        let s = chart
            .draw_series(LineSeries::new(
                m.paths[i].1.iter().copied(),
                red.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?;
        if k == 0 {
            s.label("top-5 by reward").legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 15, y)], red.stroke_width(2))
            });
        }
    }
    if let Some(g) = m.goal {
        chart
            .draw_series([Rectangle::new(
                [(g.0 - 0.1, g.1 - 0.1), (g.0 + 0.1, g.1 + 0.1)],
                RGBColor(0, 0, 200).mix(0.4).filled(),
            )])
            .map_err(|e| e.to_string())?
            .label("target zone")
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 5), (x + 10, y + 5)],
                    RGBColor(0, 0, 200).mix(0.4).filled(),
                )
            });
    }
    legend!(chart, 12).draw().map_err(|e| e.to_string())?;
    area.present().map_err(|e| e.to_string())
}

pub fn trajectory_map(stem: &Path, m: &TrajectoryMap) -> Result<Vec<PathBuf>, ReportError> {
    png_and_svg!(stem, (480, 480), draw_map, m)
}

fn draw_panels<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    maps: &[TrajectoryMap],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    for (cell, m) in area
        .split_evenly((1, maps.len().max(1)))
        .into_iter()
        .zip(maps)
    {
        draw_map(cell, m)?;
    }
    Ok(())
}

/// Trajectory maps side by side, one panel per network, as Figs 4.10–4.15
/// set Baseline-R, NN:MIME and NN:UCF101 beside each other; give the maps
/// one `bounds` so that their axes compare.
pub fn trajectory_panels(stem: &Path, maps: &[TrajectoryMap]) -> Result<Vec<PathBuf>, ReportError> {
    png_and_svg!(
        stem,
        (480 * maps.len().max(1) as u32, 480),
        draw_panels,
        maps
    )
}

/// A PCA projection (Figs 3.9–3.12, 6.3–6.5): points coloured by class.
pub struct Scatter<'a> {
    pub title: &'a str,
    pub classes: &'a [String],
    /// (class index, coordinates) per point; 2 or 3 coordinates.
    pub points: &'a [(usize, [f64; 3])],
    pub axis_labels: [String; 3],
}

fn bounds(points: &[(usize, [f64; 3])], axis: usize) -> std::ops::Range<f64> {
    let (lo, hi) = points
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), (_, p)| {
            (lo.min(p[axis]), hi.max(p[axis]))
        });
    if lo > hi {
        return -1.0..1.0;
    }
    let pad = 0.08 * (hi - lo).max(1e-9);
    (lo - pad)..(hi + pad)
}

fn draw_scatter2<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    s: &Scatter,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&area)
        .caption(s.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(bounds(s.points, 0), bounds(s.points, 1))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .x_desc(s.axis_labels[0].as_str())
        .y_desc(s.axis_labels[1].as_str())
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| e.to_string())?;
    for (ci, name) in s.classes.iter().enumerate() {
        let c = COLOURS[ci % COLOURS.len()];
        chart
            .draw_series(
                s.points
                    .iter()
                    .filter(|(k, _)| *k == ci)
                    .map(|(_, p)| Circle::new((p[0], p[1]), 5, c.filled())),
            )
            .map_err(|e| e.to_string())?
            .label(name.as_str())
            .legend(move |(x, y)| Circle::new((x + 6, y), 5, c.filled()));
    }
    legend!(chart, 13).draw().map_err(|e| e.to_string())?;
    area.present().map_err(|e| e.to_string())
}

fn draw_scatter3<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    s: &Scatter,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&area)
        .caption(s.title, ("sans-serif", 18))
        .margin(12)
        .build_cartesian_3d(
            bounds(s.points, 0),
            bounds(s.points, 1),
            bounds(s.points, 2),
        )
        .map_err(|e| e.to_string())?;
    chart.with_projection(|mut p| {
        p.pitch = 0.5;
        p.yaw = 0.7;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(|e| e.to_string())?;
    for (ci, name) in s.classes.iter().enumerate() {
        let c = COLOURS[ci % COLOURS.len()];
        chart
            .draw_series(
                s.points
                    .iter()
                    .filter(|(k, _)| *k == ci)
                    .map(|(_, p)| Circle::new((p[0], p[1], p[2]), 5, c.filled())),
            )
            .map_err(|e| e.to_string())?
            .label(name.as_str())
            .legend(move |(x, y)| Circle::new((x + 6, y), 5, c.filled()));
    }
    legend!(chart, 13).draw().map_err(|e| e.to_string())?;
    area.present().map_err(|e| e.to_string())
}

/// Writes `<stem>_2d.{png,svg}` and `<stem>_3d.{png,svg}`.
pub fn scatter(stem: &Path, s: &Scatter) -> Result<Vec<PathBuf>, ReportError> {
    let name = stem
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut out = png_and_svg!(
        stem.with_file_name(format!("{name}_2d")),
        (640, 520),
        draw_scatter2,
        s
    )?;
    out.extend(png_and_svg!(
        stem.with_file_name(format!("{name}_3d")),
        (640, 560),
        draw_scatter3,
        s
    )?);
    Ok(out)
}

/// Lines over a shared x axis (reward curves): one (name, points) per series.
pub struct Lines<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: &'a [(String, Vec<(f64, f64)>)],
}

fn draw_lines<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    l: &Lines,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let pts: Vec<(usize, [f64; 3])> = l
        .series
        .iter()
        .flat_map(|(_, p)| p.iter().map(|&(x, y)| (0, [x, y, 0.0])))
        .collect();
    let mut chart = ChartBuilder::on(&area)
        .caption(l.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(bounds(&pts, 0), bounds(&pts, 1))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .x_desc(l.x_label)
        .y_desc(l.y_label)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, (name, p)) in l.series.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(p.iter().copied(), c.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], c.stroke_width(2)));
    }
    legend!(chart, 13).draw().map_err(|e| e.to_string())?;
    area.present().map_err(|e| e.to_string())
}

pub fn lines(stem: &Path, l: &Lines) -> Result<Vec<PathBuf>, ReportError> {
    png_and_svg!(stem, (760, 480), draw_lines, l)
}

/// A table of values in [-1, 1] as coloured cells (the leaderboard's
/// extractor × shift Spearman): blue for 1, white for 0, red for -1, each
/// cell labelled with its value.
pub struct Heatmap<'a> {
    pub title: &'a str,
    pub rows: &'a [String],
    pub cols: &'a [String],
    /// `values[row][col]`, `None` drawn grey.
    pub values: &'a [Vec<Option<f64>>],
}

fn diverging(v: f64) -> RGBColor {
    let t = v.clamp(-1.0, 1.0);
    let mix = |a: u8, b: u8, f: f64| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (end, f) = if t >= 0.0 {
        (RGBColor(33, 102, 172), t)
    } else {
        (RGBColor(178, 24, 43), -t)
    };
    RGBColor(mix(255, end.0, f), mix(255, end.1, f), mix(255, end.2, f))
}

fn draw_heatmap<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    h: &Heatmap,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let (nr, nc) = (h.rows.len().max(1), h.cols.len().max(1));
    let mut chart = ChartBuilder::on(&area)
        .caption(h.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(150)
        .build_cartesian_2d(0f64..nc as f64, 0f64..nr as f64)
        .map_err(|e| e.to_string())?;
    let (cols, rows) = (h.cols.to_vec(), h.rows.to_vec());
    let label = |names: &[String], x: f64| {
        let i = x.floor() as usize;
        if (x - i as f64 - 0.5).abs() < 0.26 {
            names.get(i).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nc * 2 + 1)
        .y_labels(nr * 2 + 1)
        .x_label_formatter(&|x| label(&cols, *x))
        // Row 0 at the top.
        .y_label_formatter(&|y| label(&rows, nr as f64 - *y))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    for (ri, row) in h.values.iter().enumerate() {
        let y1 = (nr - ri) as f64;
        for (ci, v) in row.iter().enumerate() {
            let x0 = ci as f64;
            let fill = v.map_or(RGBColor(200, 200, 200), diverging);
            chart
                .draw_series([Rectangle::new(
                    [(x0, y1 - 1.0), (x0 + 1.0, y1)],
                    fill.filled(),
                )])
                .map_err(|e| e.to_string())?;
            let text = v.map_or("—".to_string(), |v| format!("{v:.2}"));
            let ink = if v.is_some_and(|v| v.abs() > 0.6) {
                WHITE
            } else {
                BLACK
            };
            chart
                .draw_series([Text::new(
                    text,
                    (x0 + 0.5, y1 - 0.5),
                    ("sans-serif", 14).into_font().color(&ink).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Center,
                        ),
                    ),
                )])
                .map_err(|e| e.to_string())?;
        }
    }
    area.present().map_err(|e| e.to_string())
}

/// Writes `<stem>.png` and `<stem>.svg`.
pub fn heatmap(stem: &Path, h: &Heatmap) -> Result<Vec<PathBuf>, ReportError> {
    let size = (
        260 + 80 * h.cols.len() as u32,
        90 + 34 * h.rows.len() as u32,
    );
    png_and_svg!(stem, size, draw_heatmap, h)
}
