//! A [`PlotSpec`] over a [`Table`] checked into a drawing job (every error before any pixel),
//! then drawn on plotters' SVG or bitmap backend with the built-in font.

use crate::grid::{contour_segments, Grid, GridFit};
use crate::table::{axis_label, format_value};
use crate::{Best, Error, Kind, PlotSpec, Table};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontTransform;
use std::path::Path;
use std::sync::Once;

/// DejaVu Sans (see `assets/DejaVuSans-LICENSE.txt`): built in so that no font is looked up.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Output format, chosen by the output file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (`.svg`).
    Svg,
    /// Portable network graphics (`.png`), 8-bit RGB.
    Png,
}

impl Format {
    /// The format of `path` by its extension (`svg` or `png`, any case).
    pub fn from_path(path: &Path) -> Result<Format, Error> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(Error::Usage(format!(
                "-o {}: the output's extension must be .svg or .png",
                path.display()
            ))),
        }
    }
}

/// A rendered picture: SVG text or PNG bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// The format of `bytes`.
    pub format: Format,
    /// The file's contents.
    pub bytes: Vec<u8>,
}

/// A contour line segment between two points.
type Segment = [(f64, f64); 2];

struct Series {
    label: Option<String>,
    pts: Vec<(f64, f64)>,
}

struct Point {
    x: f64,
    y: f64,
    color: Option<f64>,
    faint: bool,
}

enum Body {
    Lines(Vec<Series>),
    Heat {
        grid: Grid,
        values: Vec<f64>,
        contours: Vec<(String, Vec<Segment>)>,
        best: Option<(f64, f64, String)>,
    },
    Points {
        pts: Vec<Point>,
        highlight: Vec<(f64, f64, usize)>,
        faint_label: bool,
    },
}

struct Job {
    title: Option<String>,
    xlabel: String,
    ylabel: String,
    xr: (f64, f64),
    yr: (f64, f64),
    logx: bool,
    logy: bool,
    body: Body,
    cbar: Option<(String, f64, f64)>,
}

fn finite_range(v: impl Iterator<Item = f64>, log: bool, what: &str) -> Result<(f64, f64), Error> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite() && (!log || *x > 0.0)) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if lo > hi {
        let pos = if log { "positive " } else { "" };
        return Err(Error::Empty(format!("no finite {pos}value of {what}")));
    }
    Ok((lo, hi))
}

fn padded((lo, hi): (f64, f64), log: bool) -> (f64, f64) {
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let p = if b > a { (b - a) * 0.03 } else { 0.5 };
        (10f64.powf(a - p), 10f64.powf(b + p))
    } else {
        let p = if hi > lo {
            (hi - lo) * 0.03
        } else {
            lo.abs().max(1.0) * 0.5
        };
        (lo - p, hi + p)
    }
}

fn ambiguous(t: &Table, what: String, except: &[&str]) -> Error {
    let limit = (t.len() / 2).max(2);
    let list: Vec<String> = t
        .varying(except)
        .into_iter()
        .filter(|(_, v)| v.len() <= limit && v.len() <= 50)
        .map(|(n, v)| format!("{n} in {{{}}}", v.join(", ")))
        .collect();
    Error::Ambiguous {
        what,
        varying: if list.is_empty() {
            "no input column found".into()
        } else {
            list.join("; ")
        },
    }
}

fn plan(table: &Table, spec: &PlotSpec) -> Result<Job, Error> {
    let mut t = table.clone();
    for (c, v) in &spec.wheres {
        t = t.slice(c, v)?;
    }
    if spec.x.is_empty() || spec.y.is_empty() {
        return Err(Error::Usage("plot needs --x COL and --y COL".into()));
    }
    let x = t.numeric(&spec.x)?;
    let ys: Vec<&[f64]> = spec
        .y
        .iter()
        .map(|c| t.numeric(c))
        .collect::<Result<_, _>>()?;
    let color = match &spec.color {
        Some(c) => Some(t.numeric(c)?),
        None => None,
    };
    let rank = t.numeric("rank").ok();
    let kind = match spec.kind {
        Kind::Auto => match (color.is_some(), rank.is_some()) {
            (_, true) if spec.y.len() == 1 => Kind::Front,
            (true, _) => Kind::Heatmap,
            (false, _) => Kind::Line,
        },
        k => k,
    };
    let title = spec.title.clone().or_else(|| t.title.clone());
    let xlabel = axis_label(&spec.x);
    let ylabel = spec
        .y
        .iter()
        .map(|c| axis_label(c))
        .collect::<Vec<_>>()
        .join(", ");
    let (logx, logy) = (spec.logx, spec.logy);
    let y = ys[0];
    let mut cbar = None;
    let body = match kind {
        Kind::Line | Kind::Path | Kind::Auto => {
            let groups: Vec<(Option<String>, Vec<usize>)> = match &spec.group {
                None => vec![(None, (0..t.len()).collect())],
                Some(g) => {
                    let col = t.column(g)?;
                    t.distinct(g)?
                        .into_iter()
                        .map(|v| {
                            let rows = (0..t.len()).filter(|&r| col.cell(r) == v).collect();
                            (Some(format!("{} = {v}", axis_label(g))), rows)
                        })
                        .collect()
                }
            };
            let mut series = Vec::new();
            for (yi, yv) in ys.iter().enumerate() {
                for (glabel, rows) in &groups {
                    let mut pts: Vec<(f64, f64)> = rows
                        .iter()
                        .map(|&r| (x[r], yv[r]))
                        .filter(|(a, b)| a.is_finite() && b.is_finite())
                        .collect();
                    if kind != Kind::Path {
                        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    }
                    if kind != Kind::Path && pts.windows(2).any(|w| w[0].0 == w[1].0) {
                        let mut except: Vec<&str> = vec![spec.x.as_str()];
                        except.extend(spec.y.iter().map(String::as_str));
                        except.extend(spec.group.as_deref());
                        return Err(ambiguous(
                            &t,
                            format!("{} value on a line", spec.x),
                            &except,
                        ));
                    }
                    let label = match (glabel, spec.y.len() > 1) {
                        (Some(g), true) => Some(format!("{}, {g}", axis_label(&spec.y[yi]))),
                        (Some(g), false) => Some(g.clone()),
                        (None, true) => Some(axis_label(&spec.y[yi])),
                        (None, false) => None,
                    };
                    series.push(Series { label, pts });
                }
            }
            Body::Lines(series)
        }
        Kind::Heatmap | Kind::Scatter | Kind::Front => {
            let fit = if kind == Kind::Heatmap {
                Grid::from_points(x, y)
            } else {
                GridFit::Sparse
            };
            if let Some(c) = color {
                let name = spec.color.as_deref().unwrap_or_default();
                let (lo, hi) = finite_range(c.iter().copied(), false, name)?;
                cbar = Some((axis_label(name), lo, hi));
            }
            match fit {
                GridFit::Shared => {
                    let mut except = vec![spec.x.as_str(), spec.y[0].as_str()];
                    except.extend(spec.color.as_deref());
                    return Err(ambiguous(
                        &t,
                        format!("({}, {}) cell", spec.x, spec.y[0]),
                        &except,
                    ));
                }
                GridFit::Full(grid) => {
                    let c = color.unwrap_or(y);
                    let values: Vec<f64> = grid.cells.iter().map(|r| c[r.unwrap_or(0)]).collect();
                    let mut contours = Vec::new();
                    for (col, level) in &spec.contours {
                        let v = t.numeric(col)?;
                        let cv: Vec<f64> = grid.cells.iter().map(|r| v[r.unwrap_or(0)]).collect();
                        let label = named_value(col, *level);
                        contours.push((label, contour_segments(&grid, &cv, *level)));
                    }
                    let best = best_cell(&grid, &values, spec, x, y);
                    Body::Heat {
                        grid,
                        values,
                        contours,
                        best,
                    }
                }
                GridFit::Sparse => {
                    if !spec.contours.is_empty() {
                        return Err(Error::Usage(
                            "--contour needs a heat map: the rows do not fill a grid of --x and --y"
                                .into(),
                        ));
                    }
                    let faint = |r: usize| rank.is_some_and(|k| k[r] > 0.0);
                    let pts = (0..t.len())
                        .filter(|&r| x[r].is_finite() && y[r].is_finite())
                        .map(|r| Point {
                            x: x[r],
                            y: y[r],
                            color: color.map(|c| c[r]),
                            faint: kind == Kind::Front && faint(r),
                        })
                        .collect::<Vec<_>>();
                    let mut highlight = Vec::new();
                    for &h in &spec.highlight {
                        let Some(r) = t.source_rows().iter().position(|&s| s == h) else {
                            return Err(Error::Usage(format!(
                                "--highlight {h}: no such row in the (sliced) table of {} rows",
                                table.len()
                            )));
                        };
                        highlight.push((x[r], y[r], h));
                    }
                    let faint_label = pts.iter().any(|p| p.faint);
                    Body::Points {
                        pts,
                        highlight,
                        faint_label,
                    }
                }
            }
        }
    };
    let (xr, yr) = match &body {
        Body::Heat { grid, .. } => {
            let ex = Grid::edges(&grid.xs, logx);
            let ey = Grid::edges(&grid.ys, logy);
            ((ex[0], ex[ex.len() - 1]), (ey[0], ey[ey.len() - 1]))
        }
        Body::Lines(s) => {
            let it = || s.iter().flat_map(|s| s.pts.iter());
            (
                padded(finite_range(it().map(|p| p.0), logx, &spec.x)?, logx),
                padded(finite_range(it().map(|p| p.1), logy, &ylabel)?, logy),
            )
        }
        Body::Points { pts, .. } => (
            padded(finite_range(pts.iter().map(|p| p.x), logx, &spec.x)?, logx),
            padded(
                finite_range(pts.iter().map(|p| p.y), logy, &spec.y[0])?,
                logy,
            ),
        ),
    };
    Ok(Job {
        title,
        xlabel,
        ylabel,
        xr,
        yr,
        logx,
        logy,
        body,
        cbar,
    })
}

fn best_cell(
    grid: &Grid,
    values: &[f64],
    spec: &PlotSpec,
    x: &[f64],
    y: &[f64],
) -> Option<(f64, f64, String)> {
    let better = |a: f64, b: f64| match spec.best {
        Best::Max => a > b,
        Best::Min => a < b,
        Best::None => false,
    };
    if spec.best == Best::None {
        return None;
    }
    let mut best: Option<usize> = None;
    for (k, v) in values.iter().enumerate() {
        if v.is_finite() && best.is_none_or(|b| better(*v, values[b])) {
            best = Some(k);
        }
    }
    let r = grid.cells[best?]?;
    let c = spec.color.as_deref().unwrap_or(&spec.y[0]);
    Some((
        x[r],
        y[r],
        format!(
            "best: {} at {}, {}",
            named_value(c, values[best?]),
            named_value(&spec.x, x[r]),
            named_value(&spec.y[0], y[r])
        ),
    ))
}

/// "force variation = 773.6 N" from `force_variation_N` and 773.6.
fn named_value(col: &str, v: f64) -> String {
    let label = axis_label(col);
    match label.strip_suffix(')').and_then(|l| l.rsplit_once(" (")) {
        Some((name, unit)) => format!("{name} = {} {unit}", format_value(v)),
        None => format!("{label} = {}", format_value(v)),
    }
}

/// Viridis, by linear interpolation between eight of its colours.
fn viridis(t: f64) -> RGBColor {
    const C: [(u8, u8, u8); 8] = [
        (68, 1, 84),
        (70, 50, 126),
        (54, 92, 141),
        (39, 127, 142),
        (31, 161, 135),
        (74, 193, 109),
        (160, 218, 57),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * 7.0;
    let k = (s.floor() as usize).min(6);
    let f = s - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (C[k], C[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn fail<E: std::fmt::Debug>(e: E) -> Error {
    Error::Render(format!("{e:?}"))
}

fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    job: &Job,
    s: f64,
) -> Result<(), Error> {
    root.fill(&WHITE).map_err(fail)?;
    let (w, _) = root.dim_in_pixel();
    let bar_w = (120.0 * s) as u32;
    let (main, bar) = if job.cbar.is_some() && w > 2 * bar_w {
        let (a, b) = root.split_horizontally(w - bar_w);
        (a, Some(b))
    } else {
        (root.clone(), None)
    };
    let (x, y) = (job.xr.0..job.xr.1, job.yr.0..job.yr.1);
    match (job.logx, job.logy) {
        (false, false) => chart(&main, x, y, job, s)?,
        (true, false) => chart(&main, x.log_scale(), y, job, s)?,
        (false, true) => chart(&main, x, y.log_scale(), job, s)?,
        (true, true) => chart(&main, x.log_scale(), y.log_scale(), job, s)?,
    }
    if let (Some(bar), Some((label, lo, hi))) = (bar, &job.cbar) {
        colour_bar(&bar, label, *lo, *hi, s, job.title.is_some())?;
    }
    root.present().map_err(fail)
}

fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
    lo: f64,
    hi: f64,
    s: f64,
    titled: bool,
) -> Result<(), Error> {
    let (_, h) = area.dim_in_pixel();
    let top = ((if titled { 50.0 } else { 20.0 }) * s) as i32;
    let bottom = h as i32 - (60.0 * s) as i32;
    let (x0, x1) = ((10.0 * s) as i32, (30.0 * s) as i32);
    let steps = 128;
    for k in 0..steps {
        let ya = bottom - (bottom - top) * k / steps;
        let yb = bottom - (bottom - top) * (k + 1) / steps;
        let c = viridis((k as f64 + 0.5) / steps as f64);
        area.draw(&Rectangle::new([(x0, yb), (x1, ya)], c.filled()))
            .map_err(fail)?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))
    .map_err(fail)?;
    let font = (FAMILY, 13.0 * s).into_font().color(&BLACK);
    for k in 0..5 {
        let v = if k == 4 {
            hi
        } else {
            lo + (hi - lo) * k as f64 / 4.0
        };
        let py = bottom - (bottom - top) * k / 4;
        area.draw(&Text::new(
            format_value(v),
            (x1 + (4.0 * s) as i32, py - (6.0 * s) as i32),
            font.clone(),
        ))
        .map_err(fail)?;
    }
    let rot = (FAMILY, 15.0 * s)
        .into_font()
        .transform(FontTransform::Rotate270)
        .color(&BLACK);
    area.draw(&Text::new(
        label.to_string(),
        (
            (95.0 * s) as i32,
            (top + bottom) / 2 + (label.len() as f64 * 3.5 * s) as i32,
        ),
        rot,
    ))
    .map_err(fail)
}

fn chart<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    xr: X,
    yr: Y,
    job: &Job,
    s: f64,
) -> Result<(), Error>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut b = ChartBuilder::on(area);
    b.margin((15.0 * s) as u32)
        .x_label_area_size((50.0 * s) as u32)
        .y_label_area_size((75.0 * s) as u32);
    if let Some(t) = &job.title {
        let (text, size) = fit_title(t, area.dim_in_pixel().0 as f64, s);
        b.caption(text, (FAMILY, size));
    }
    let mut c = b.build_cartesian_2d(xr, yr).map_err(fail)?;
    let fmt = |v: &f64| format_value(*v);
    c.configure_mesh()
        .x_desc(job.xlabel.as_str())
        .y_desc(job.ylabel.as_str())
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .label_style((FAMILY, 13.0 * s))
        .axis_desc_style((FAMILY, 15.0 * s))
        .light_line_style(RGBAColor(0, 0, 0, 0.05))
        .bold_line_style(RGBAColor(0, 0, 0, 0.12))
        .draw()
        .map_err(fail)?;
    let sw = (2.0 * s).max(1.0) as u32;
    let r = (3.5 * s).max(1.0) as i32;
    let mut legend = false;
    match &job.body {
        Body::Lines(series) => {
            for (k, sr) in series.iter().enumerate() {
                let col = PALETTE[k % PALETTE.len()];
                let d = c
                    .draw_series(std::iter::once(PathElement::new(
                        sr.pts.clone(),
                        col.stroke_width(sw),
                    )))
                    .map_err(fail)?;
                if let Some(l) = &sr.label {
                    legend = true;
                    d.label(l.as_str()).legend(move |(x, y)| {
                        Rectangle::new([(x, y - 2), (x + 18, y + 2)], col.filled())
                    });
                }
            }
        }
        Body::Heat {
            grid,
            values,
            contours,
            best,
        } => {
            let (lo, hi) = job.cbar.as_ref().map_or((0.0, 1.0), |b| (b.1, b.2));
            let span = if hi > lo { hi - lo } else { 1.0 };
            let ex = Grid::edges(&grid.xs, job.logx);
            let ey = Grid::edges(&grid.ys, job.logy);
            let nx = grid.xs.len();
            c.draw_series(values.iter().enumerate().map(|(k, v)| {
                let (i, j) = (k % nx, k / nx);
                let style = if v.is_finite() {
                    viridis((v - lo) / span).filled()
                } else {
                    RGBColor(215, 215, 215).filled()
                };
                Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], style)
            }))
            .map_err(fail)?;
            for (k, (label, segs)) in contours.iter().enumerate() {
                let col = [WHITE, RGBColor(255, 80, 80), RGBColor(80, 200, 255)][k % 3];
                let d = c
                    .draw_series(
                        segs.iter()
                            .map(|sg| PathElement::new(sg.to_vec(), col.stroke_width(sw))),
                    )
                    .map_err(fail)?;
                let label = if segs.is_empty() {
                    format!("{label} (not reached)")
                } else {
                    label.clone()
                };
                legend = true;
                d.label(label).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 2), (x + 18, y + 2)], col.filled())
                });
            }
            if let Some((bx, by, label)) = best {
                let d = c
                    .draw_series(std::iter::once(Cross::new(
                        (*bx, *by),
                        (6.0 * s) as i32,
                        RED.stroke_width(sw + 1),
                    )))
                    .map_err(fail)?;
                legend = true;
                d.label(label.as_str())
                    .legend(move |(x, y)| Cross::new((x + 9, y), 5, RED.stroke_width(2)));
            }
        }
        Body::Points {
            pts,
            highlight,
            faint_label,
        } => {
            let (lo, hi) = job.cbar.as_ref().map_or((0.0, 1.0), |b| (b.1, b.2));
            let span = if hi > lo { hi - lo } else { 1.0 };
            let colour = |p: &Point| match p.color {
                Some(v) if v.is_finite() => viridis((v - lo) / span),
                Some(_) => RGBColor(160, 160, 160),
                None => PALETTE[0],
            };
            c.draw_series(
                pts.iter()
                    .filter(|p| p.faint)
                    .map(|p| Circle::new((p.x, p.y), r, colour(p).mix(0.25).filled())),
            )
            .map_err(fail)?;
            c.draw_series(
                pts.iter()
                    .filter(|p| !p.faint)
                    .map(|p| Circle::new((p.x, p.y), r, colour(p).filled())),
            )
            .map_err(fail)?;
            if *faint_label {
                legend = true;
                c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                    .map_err(fail)?
                    .label("dominated (rank > 0)")
                    .legend(move |(x, y)| Circle::new((x + 9, y), 4, BLACK.mix(0.25).filled()));
            }
            for (hx, hy, row) in highlight {
                legend = true;
                c.draw_series(std::iter::once(Circle::new(
                    (*hx, *hy),
                    2 * r,
                    RED.stroke_width(sw),
                )))
                .map_err(fail)?
                .label(format!("row {row}"))
                .legend(move |(x, y)| Circle::new((x + 9, y), 5, RED.stroke_width(2)));
            }
        }
    }
    if legend {
        c.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FAMILY, 13.0 * s))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(fail)?;
    }
    Ok(())
}

fn register_font() -> Result<(), Error> {
    static ONCE: Once = Once::new();
    let mut ok = true;
    ONCE.call_once(|| {
        ok = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok();
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Render(
            "the built-in font is not a valid font".into(),
        ))
    }
}

/// Draw `table` as `spec` says, to an image of `format`. Every check (columns, slices, grid)
/// happens before drawing, so an error leaves nothing half-drawn.
pub fn render(table: &Table, spec: &PlotSpec, format: Format) -> Result<Image, Error> {
    if spec.width < 100 || spec.height < 100 || spec.width > 20000 || spec.height > 20000 {
        return Err(Error::Usage(format!(
            "size {}x{}: width and height must be 100 to 20000 pixels",
            spec.width, spec.height
        )));
    }
    if !(spec.dpi.is_finite() && (10.0..=1200.0).contains(&spec.dpi)) {
        return Err(Error::Usage(format!(
            "--dpi {}: must be 10 to 1200",
            spec.dpi
        )));
    }
    let job = plan(table, spec)?;
    register_font()?;
    let s = spec.dpi / 100.0;
    let size = (spec.width, spec.height);
    let bytes = match format {
        Format::Svg => {
            let mut text = String::new();
            draw_on(
                SVGBackend::with_string(&mut text, size).into_drawing_area(),
                &job,
                s,
            )?;
            text.into_bytes()
        }
        Format::Png => {
            let mut rgb = vec![0u8; spec.width as usize * spec.height as usize * 3];
            draw_on(
                BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area(),
                &job,
                s,
            )?;
            encode_png(&rgb, spec.width, spec.height, spec.dpi)?
        }
    };
    Ok(Image { format, bytes })
}

fn encode_png(rgb: &[u8], w: u32, h: u32, dpi: f64) -> Result<Vec<u8>, Error> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    let ppm = (dpi / 0.0254).round() as u32;
    enc.set_pixel_dims(Some(png::PixelDimensions {
        xppu: ppm,
        yppu: ppm,
        unit: png::Unit::Meter,
    }));
    let mut wr = enc.write_header().map_err(fail)?;
    wr.write_image_data(rgb).map_err(fail)?;
    wr.finish().map_err(fail)?;
    Ok(out)
}

/// Draw `table` to the file `path` (SVG or PNG by its extension): rendered in memory, written
/// to a temporary file beside it and renamed, so a failure leaves no output file.
pub fn write_plot(table: &Table, spec: &PlotSpec, path: &Path) -> Result<(), Error> {
    let format = Format::from_path(path)?;
    let image = render(table, spec, format)?;
    let werr = |e: std::io::Error| Error::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    if let Err(e) = std::fs::write(&tmp, &image.bytes) {
        let _ = std::fs::remove_file(&tmp);
        return Err(werr(e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        werr(e)
    })
}

/// A title that fits `width` pixels: 20 px (times `s`), shrunk down to 12 px for a long one (a
/// file's command line), then cut with an ellipsis. DejaVu Sans averages under 0.6 em a glyph.
fn fit_title(title: &str, width: f64, s: f64) -> (String, f64) {
    const EM: f64 = 0.6;
    let room = 0.95 * width;
    let chars = title.chars().count().max(1) as f64;
    let size = (room / (EM * chars)).clamp(12.0 * s, 20.0 * s);
    let fits = (room / (EM * size)) as usize;
    if title.chars().count() <= fits {
        return (title.to_string(), size);
    }
    let cut: String = title.chars().take(fits.saturating_sub(1)).collect();
    (format!("{}\u{2026}", cut.trim_end()), size)
}
