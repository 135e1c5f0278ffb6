//! Line charts as PNG and SVG (plotters), for every subcommand's figures.
//!
//! A figure is a grid of panels; each panel holds one or more labelled series (the library's
//! figure data, [`hyflight_sim::report::figure`]). Short series
//! (≤ 40 points, e.g. a quantity against O/F) are drawn with markers as well as lines.
//! The font (DejaVu Sans, see `assets/DejaVuSans-LICENSE.txt`) is embedded, so figures look the
//! same on every machine.

use crate::{CliError, CliResult};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

pub use hyflight_sim::report::{Figure, Panel};

/// Writes `dir/<stem>.png` and `.svg` of a library figure ([`write_figure`]).
pub fn write(dir: &Path, fig: &Figure) -> CliResult<()> {
    write_figure(&dir.join(&fig.stem), &fig.title, &fig.panels, fig.columns)
}

/// A series longer than this is thinned to its first, min, max and last point per x-bucket
/// ([`thin`]): a panel is 640 px wide, so no visible detail is lost.
const THIN_BUCKETS: usize = 800;

/// Thin `pts` (in drawing order) to at most 4 points per bucket of `buckets` equal x-intervals of
/// `x_range`: the bucket's first, lowest, highest and last point, in drawing order, so that
/// every peak and step a figure can show survives. Short series are returned whole.
pub fn thin(pts: &[(f64, f64)], (x0, x1): (f64, f64), buckets: usize) -> Vec<(f64, f64)> {
    if pts.len() <= 4 * buckets || x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        return pts.to_vec();
    }
    let scale = buckets as f64 / (x1 - x0);
    let bucket = |x: f64| (((x - x0) * scale) as usize).min(buckets - 1);
    let mut out = Vec::with_capacity(4 * buckets + 4);
    let mut i = 0;
    while i < pts.len() {
        let b = bucket(pts[i].0);
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < pts.len() && bucket(pts[j].0) == b {
            if pts[j].1 < pts[lo].1 {
                lo = j;
            }
            if pts[j].1 > pts[hi].1 {
                hi = j;
            }
            j += 1;
        }
        let mut keep = [i, lo, hi, j - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for k in keep {
            if k != last {
                out.push(pts[k]);
                last = k;
            }
        }
        i = j;
    }
    out
}

const PANEL_W: u32 = 640;
const PANEL_H: u32 = 420;
const TITLE_H: u32 = 44;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // The embedded font is a valid TrueType file; if registration failed anyway, plotters
        // reports a font error at drawing time, which becomes a CliError::Plot.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        );
    });
}

/// Colour of the i-th series: a palette that reads well on white and in greyscale.
fn colour(i: usize) -> RGBColor {
    const P: [RGBColor; 8] = [
        RGBColor(0, 90, 181),
        RGBColor(220, 50, 32),
        RGBColor(0, 150, 80),
        RGBColor(230, 140, 0),
        RGBColor(120, 60, 170),
        RGBColor(0, 160, 190),
        RGBColor(140, 90, 40),
        RGBColor(90, 90, 90),
    ];
    P[i % P.len()]
}

/// Writes `<path_stem>.png` and `<path_stem>.svg`: `panels` on a grid of `columns` columns
/// under a figure `title`.
pub fn write_figure(
    path_stem: &Path,
    title: &str,
    panels: &[Panel],
    columns: usize,
) -> CliResult<()> {
    register_font();
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let size = (PANEL_W * columns as u32, PANEL_H * rows as u32 + TITLE_H);
    if let Some(dir) = path_stem.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| CliError::io(dir, e))?;
        }
    }
    let png = with_extension(path_stem, "png");
    let svg = with_extension(path_stem, "svg");
    // Ranges and thinned series once, for both formats.
    let panels: Vec<Prepared> = panels.iter().map(Prepared::of).collect();
    let panels = panels.as_slice();
    // Both formats drawn at once, each into a temporary file renamed when whole.
    let (a, b) = rayon::join(
        || {
            let tmp = temp_beside(&png);
            let r = (|| {
                let mut pixels = vec![0u8; 3 * size.0 as usize * size.1 as usize];
                {
                    let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
                    draw(&root, title, panels, columns, rows).map_err(|m| plot_error(&png, m))?;
                    root.present()
                        .map_err(|e| plot_error(&png, e.to_string()))?;
                }
                encode_png(&tmp, size, &pixels).map_err(|e| plot_error(&png, e.to_string()))
            })();
            finish(r, &tmp, &png)
        },
        || {
            let tmp = temp_beside(&svg);
            let r = (|| {
                let root = SVGBackend::new(&tmp, size).into_drawing_area();
                draw(&root, title, panels, columns, rows).map_err(|m| plot_error(&svg, m))?;
                root.present().map_err(|e| plot_error(&svg, e.to_string()))
            })();
            finish(r, &tmp, &svg)
        },
    );
    a.and(b)
}

/// Writes 8-bit RGB `pixels` (`size` = width × height) as a PNG file: fast deflate with the
/// fixed `Paeth` row filter. The PNG encoder's default adaptive filter tries all five filters on
/// every row: 27 M of the 41 M instructions of encoding the Appendix A flight figure. `Paeth`
/// alone takes 10 M and gives a file 7 % larger (371 kB against 347 kB); `Sub`, `Up` and no
/// filter give 2.3, 3.1 and 5.4 times the size.
fn encode_png(path: &Path, size: (u32, u32), pixels: &[u8]) -> Result<(), png::EncodingError> {
    let file = std::fs::File::create(path)?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), size.0, size.1);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::FilterType::Paeth);
    enc.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
    let mut w = enc.write_header()?;
    w.write_image_data(pixels)?;
    w.finish()
}

/// A temporary name beside `path` with the same extension (plotters picks the format itself).
fn temp_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".tmp-{}-{name}", std::process::id()))
}

/// Rename the whole temporary file over `path`, or remove it on error.
fn finish(r: CliResult<()>, tmp: &Path, path: &Path) -> CliResult<()> {
    match r {
        Ok(()) => std::fs::rename(tmp, path).map_err(|e| CliError::io(path, e)),
        Err(e) => {
            let _ = std::fs::remove_file(tmp);
            Err(e)
        }
    }
}

fn with_extension(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn plot_error(path: &Path, message: String) -> CliError {
    CliError::Plot {
        path: path.to_path_buf(),
        message,
    }
}

/// A panel ready to draw: its axis ranges and its series' finite points, thinned ([`thin`]).
struct Prepared<'a> {
    panel: &'a Panel,
    x: (f64, f64),
    y: (f64, f64),
    series: Vec<Vec<(f64, f64)>>,
}

impl<'a> Prepared<'a> {
    fn of(panel: &'a Panel) -> Self {
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let all = || {
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().filter(finite))
        };
        let x = range(all().map(|p| p.0));
        let (y0, mut y1) = range(all().map(|p| p.1));
        // Headroom above the curves for the legend's box (one line per labelled series).
        let labels = panel.series.iter().filter(|s| !s.label.is_empty()).count();
        if labels > 1 {
            y1 += (y1 - y0) * (0.06 * labels as f64).min(0.5);
        }
        let series = panel
            .series
            .iter()
            .map(|s| {
                let pts: Vec<(f64, f64)> = s.points.iter().filter(finite).copied().collect();
                thin(&pts, x, THIN_BUCKETS)
            })
            .collect();
        Prepared {
            panel,
            x,
            y: (y0, y1),
            series,
        }
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Prepared],
    columns: usize,
    rows: usize,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (head, body) = root.split_vertically(TITLE_H);
    head.titled(title, ("sans-serif", 24).into_font())
        .map_err(err)?;
    let areas = body.split_evenly((rows, columns));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_panel(area, panel)?;
    }
    Ok(())
}

/// Axis range of finite values, padded by 5 %; a degenerate range is widened.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// The corner of the panel where the curves leave the most room for the legend: the one whose
/// box (40 % of the width, a height growing with the number of labels) holds the fewest points.
fn legend_corner(panel: &Panel, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> SeriesLabelPosition {
    let n = panel.series.iter().filter(|s| !s.label.is_empty()).count() as f64;
    let h = (0.08 * n + 0.05).min(0.6);
    let w = 0.4;
    let corners = [
        (SeriesLabelPosition::UpperRight, 1.0 - w, 1.0 - h),
        (SeriesLabelPosition::LowerRight, 1.0 - w, 0.0),
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - h),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
    ];
    let (sx, sy) = ((x1 - x0).max(1e-300), (y1 - y0).max(1e-300));
    let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
    for (pos, cx, cy) in corners {
        let mut count = 0;
        for s in &panel.series {
            // Sample long series (and the segments between points) evenly.
            let step = (s.points.len() / 400).max(1);
            for w2 in s.points.windows(2).step_by(step) {
                for t in [0.0, 0.5] {
                    let (u, v) = (
                        (w2[0].0 + t * (w2[1].0 - w2[0].0) - x0) / sx,
                        (w2[0].1 + t * (w2[1].1 - w2[0].1) - y0) / sy,
                    );
                    if u >= cx && u <= cx + w && v >= cy && v <= cy + h {
                        count += 1;
                    }
                }
            }
        }
        if count < best.1 {
            best = (pos, count);
        }
    }
    best.0
}

/// A tick label for an axis spanning `span`: as many decimals as the finest tick spacing
/// plotters may choose (down to about a fiftieth of the span) needs, no "-0", exponent form for
/// extreme magnitudes.
fn tick(v: f64, span: f64) -> String {
    let a = v.abs();
    let step = (span / 50.0).abs();
    if a < 1e-12 * span.abs().max(1e-300) || a == 0.0 {
        return "0".into();
    }
    if a >= 1e6 || (a < 1e-3 && step < 1e-4) {
        return format!("{v:.2e}");
    }
    let decimals = if step > 0.0 {
        (-(step.log10().floor()) as i32).clamp(0, 8) as usize
    } else {
        3
    };
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    prepared: &Prepared,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let panel = prepared.panel;
    let ((x0, x1), (y0, y1)) = (prepared.x, prepared.y);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18).into_font())
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .light_line_style(RGBColor(235, 235, 235))
        .x_label_formatter(&|v| tick(*v, x1 - x0))
        .y_label_formatter(&|v| tick(*v, y1 - y0))
        .label_style(("sans-serif", 13).into_font())
        .axis_desc_style(("sans-serif", 14).into_font())
        .draw()
        .map_err(err)?;
    let mut labelled = false;
    for (i, (s, pts)) in panel.series.iter().zip(&prepared.series).enumerate() {
        let c = colour(i);
        // Long, steep series are drawn 1 px wide: plotters' wide-line rasterizer smears nearly
        // vertical segments (a jump between two 10 ms samples) far outside the panel.
        let width = if pts.len() <= 40 { 2 } else { 1 };
        let line = chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(width)))
            .map_err(err)?;
        if !s.label.is_empty() {
            labelled = true;
            line.label(s.label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
            });
        }
        if pts.len() <= 40 {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .map_err(err)?;
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font(("sans-serif", 13).into_font())
            .position(legend_corner(panel, (x0, x1), (y0, y1)))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Thinning keeps the extremes and the ends, and shortens a long series.
    #[test]
    fn thin_keeps_extremes_and_ends() {
        let pts: Vec<(f64, f64)> = (0..100_000)
            .map(|i| {
                let x = i as f64 * 1e-3;
                (x, if i == 54_321 { 50.0 } else { x.sin() })
            })
            .collect();
        let t = thin(&pts, (0.0, 100.0), 800);
        assert!(t.len() <= 4 * 800 && t.len() > 800, "{}", t.len());
        assert_eq!(t.first(), pts.first());
        assert_eq!(t.last(), pts.last());
        assert!(t.iter().any(|p| p.1 == 50.0), "the spike survives");
        let min = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert!(t.iter().any(|p| p.1 == min));
        assert!(t.windows(2).all(|w| w[0].0 <= w[1].0), "drawing order kept");
        let short = &pts[..100];
        assert_eq!(thin(short, (0.0, 0.1), 800), short.to_vec());
    }

    #[test]
    fn writes_png_and_svg_and_skips_non_finite_points() {
        let dir = std::env::temp_dir().join(format!("hyflight-plot-{}", std::process::id()));
        let stem = dir.join("fig");
        let panel = Panel::new("test", "x [s]", "y [m]")
            .with(
                "a",
                (0..100).map(|i| (i as f64, (i as f64).sin())).collect(),
            )
            .with("b", vec![(0.0, 1.0), (f64::NAN, 2.0), (3.0, 0.5)]);
        write_figure(&stem, "figure", &[panel.clone(), panel], 2).unwrap();
        assert!(std::fs::metadata(dir.join("fig.png")).unwrap().len() > 1000);
        assert!(std::fs::read_to_string(dir.join("fig.svg"))
            .unwrap()
            .contains("<svg"));
        if std::env::var_os("HYFLIGHT_KEEP_PLOT").is_none() {
            std::fs::remove_dir_all(&dir).ok();
        }
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick(-0.0, 1.0), "0");
        assert_eq!(tick(10.0, 100.0), "10");
        assert_eq!(tick(0.25, 1.0), "0.25");
        assert_eq!(tick(339_700.0, 300_000.0), "339700");
        assert_eq!(tick(2.5e7, 1e7), "2.50e7");
        // A narrow range keeps the digits that tell the ticks apart.
        assert_eq!(tick(0.8552, 0.002), "0.8552");
        assert_eq!(tick(0.855, 0.002), "0.855");
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(range([2.0, 2.0].into_iter()), (1.9, 2.1));
        assert_eq!(range(std::iter::empty()), (0.0, 1.0));
    }
}
