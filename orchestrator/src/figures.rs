//! The evaluation's figures (plotters: SVG and PNG) and its `report.html`.
//!
//! The figure is the paper's quantitative comparison: SR (top row) and AEL (bottom row)
//! against speed ratio, one panel per pattern, one line per method with its 95 % band.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::checkpoint::write_atomic;
use crate::eval::{Protocol, Summary, UnitTiming};

/// DejaVu Sans (matplotlib's default font; licence in `orchestrator/assets/LICENSE_DEJAVU`), so
/// PNG text renders the same on every machine without system fonts.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // the bytes are a valid TrueType font, so this cannot fail at run time
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

const W: u32 = 360;
const H: u32 = 300;

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, s: &Summary, patterns: &[String], title: &str) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing the figure: {e:?}");
    root.fill(&WHITE).map_err(err)?;
    let (top, body) = root.split_vertically(36);
    top.draw(&Text::new(title.to_string(), (10, 10), ("sans-serif", 16).into_font())).map_err(err)?;
    let panels = body.split_evenly((2, patterns.len().max(1)));
    let methods: Vec<&String> = s.methods.keys().collect();
    let max_x = s.cells.iter().map(|c| c.speed[1]).fold(0.1, f64::max);
    for (row, metric) in ["SR", "AEL"].iter().enumerate() {
        for (col, pat) in patterns.iter().enumerate() {
            let area = &panels[row * patterns.len() + col];
            let y_max = if row == 0 { 1.0 } else { s.max_steps as f64 };
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{} — {metric}", pat.replace('_', " ")), ("sans-serif", 14))
                .margin(8)
                .x_label_area_size(30)
                .y_label_area_size(40)
                .build_cartesian_2d(0.0..max_x, 0.0..y_max)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("speed ratio")
                .light_line_style(WHITE.mix(0.0))
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(err)?;
            for (k, m) in methods.iter().enumerate() {
                let color = Palette99::pick(k).to_rgba();
                let mut pts: Vec<(f64, f64, f64, f64)> = s
                    .cells
                    .iter()
                    .filter(|c| &c.method == *m && &c.pattern == pat)
                    .map(|c| {
                        let x = c.speed[1];
                        if row == 0 {
                            (x, c.stats.sr, c.stats.sr_ci[0], c.stats.sr_ci[1])
                        } else {
                            (x, c.stats.ael, c.stats.ael_ci[0].max(0.0), c.stats.ael_ci[1].min(y_max))
                        }
                    })
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                if pts.is_empty() {
                    continue;
                }
                let band: Vec<(f64, f64)> =
                    pts.iter().map(|p| (p.0, p.3)).chain(pts.iter().rev().map(|p| (p.0, p.2))).collect();
                chart.draw_series(std::iter::once(Polygon::new(band, color.mix(0.15).filled()))).map_err(err)?;
                let series = chart
                    .draw_series(LineSeries::new(pts.iter().map(|p| (p.0, p.1)), color.stroke_width(2)))
                    .map_err(err)?;
                if row == 0 && col == 0 {
                    series
                        .label(m.as_str())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)));
                }
                chart.draw_series(pts.iter().map(|p| Circle::new((p.0, p.1), 3, color.filled()))).map_err(err)?;
            }
            if row == 0 && col == 0 {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 11))
                    .position(SeriesLabelPosition::LowerLeft)
                    .draw()
                    .map_err(err)?;
            }
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// `sr_ael.svg` and `sr_ael.png` in `dir`.
pub fn eval_figures(s: &Summary, p: &Protocol, dir: &Path, device: &str, objects: usize) -> Result<()> {
    register_font();
    let (w, h) = (W * p.patterns.len().max(1) as u32, 2 * H + 36);
    let title = format!(
        "SR and AEL against speed ratio ({} seed(s) × {} episodes × {} objects per point, 95 % bands; {device})",
        p.seeds, p.episodes, objects
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        draw(&root, s, &p.patterns, &title)?;
    }
    write_atomic(&dir.join("sr_ael.svg"), svg.as_bytes())?;
    // the bitmap encoder writes to a path: a temporary name in the same folder, renamed into
    // place, keeps the write atomic
    let tmp = dir.join(".sr_ael.tmp.png");
    {
        let root = BitMapBackend::new(&tmp, (w, h)).into_drawing_area();
        draw(&root, s, &p.patterns, &title)?;
    }
    std::fs::rename(&tmp, dir.join("sr_ael.png"))?;
    Ok(())
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// `report.html`: the tables, the figure, the exact command and protocol, devices, wall time and
/// the episodes/s of each method on each device (from the units' own timings).
pub fn report(s: &Summary, p: &Protocol, dir: &Path, timings: &[UnitTiming], wall_s: f64) -> Result<()> {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>GraspARL evaluation</title><style>\
         body{{font-family:sans-serif;margin:2em}}table{{border-collapse:collapse;margin:1em 0}}\
         td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}}th{{background:#eee}}\
         td:first-child,th:first-child{{text-align:left}}pre{{background:#f6f6f6;padding:1em;overflow:auto}}\
         </style></head><body><h1>GraspARL evaluation</h1>\
         <p>Device: <b>{}</b> ({} backend); wall time of the last invocation {:.1} s; {} episodes of at most {} steps.</p>\
         <pre>{}</pre><h2>Overall</h2><table><tr><th>method</th><th>episodes</th><th>SR</th><th>SR 95 % CI</th>\
         <th>AEL</th><th>AEL 95 % CI</th><th>collisions</th><th>fell off</th></tr>",
        esc(&crate::eval::devices(timings)),
        esc(&p.backend),
        wall_s,
        s.methods.values().map(|m| m.episodes).sum::<usize>(),
        s.max_steps,
        esc(&p.command)
    );
    for (m, st) in &s.methods {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.3}–{:.3}</td><td>{:.1}</td><td>{:.1}–{:.1}</td>\
             <td>{:.3}</td><td>{:.3}</td></tr>",
            esc(m),
            st.episodes,
            st.sr,
            st.sr_ci[0],
            st.sr_ci[1],
            st.ael,
            st.ael_ci[0],
            st.ael_ci[1],
            st.collision_rate,
            st.fall_rate
        );
    }
    h += "</table><h2>By speed band</h2><table><tr><th>method</th><th>pattern</th><th>speed</th><th>episodes</th>\
          <th>SR</th><th>SR 95 % CI</th><th>AEL</th><th>fell off</th></tr>";
    for b in &s.bands {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>({:.1}, {:.1}]</td><td>{}</td><td>{:.3}</td><td>{:.3}–{:.3}</td>\
             <td>{:.1}</td><td>{:.3}</td></tr>",
            esc(&b.method),
            esc(b.pattern.as_deref().unwrap_or("all")),
            b.speed[0],
            b.speed[1],
            b.stats.episodes,
            b.stats.sr,
            b.stats.sr_ci[0],
            b.stats.sr_ci[1],
            b.stats.ael,
            b.stats.fall_rate
        );
    }
    h += "</table><h2>Throughput</h2><table><tr><th>method</th><th>device</th><th>units</th><th>episodes</th>\
          <th>seconds</th><th>episodes/s</th></tr>";
    for t in crate::eval::throughput(timings) {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td><td>{:.1}</td></tr>",
            esc(&t.method),
            esc(&t.device),
            t.units,
            t.episodes,
            t.seconds,
            t.episodes as f64 / t.seconds.max(1e-9)
        );
    }
    h += "</table><p>Seconds are the units' own wall times; a process's first unit includes compilation.</p>\
          <h2>SR and AEL against speed ratio</h2><img src=\"sr_ael.svg\" style=\"max-width:100%\">";
    for pat in &p.patterns {
        let _ = write!(h, "<h3>{}</h3><table><tr><th>method</th>", esc(pat));
        for iv in &p.intervals {
            let _ = write!(h, "<th>({:.1}, {:.1}]</th>", iv[0], iv[1]);
        }
        h += "</tr>";
        for m in s.methods.keys() {
            let _ = write!(h, "<tr><td>{}</td>", esc(m));
            for iv in &p.intervals {
                let c = s.cells.iter().find(|c| &c.method == m && &c.pattern == pat && c.speed == *iv);
                match c {
                    Some(c) => {
                        let _ = write!(h, "<td>{:.2} / {:.0}</td>", c.stats.sr, c.stats.ael);
                    }
                    None => h += "<td>-</td>",
                }
            }
            h += "</tr>";
        }
        h += "</table><p>cells: SR / AEL</p>";
    }
    h += "<h2>Per object</h2><table><tr><th>method</th><th>object</th><th>episodes</th><th>SR</th><th>AEL</th></tr>";
    for o in &s.objects {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.1}</td></tr>",
            esc(&o.method),
            esc(&o.object),
            o.stats.episodes,
            o.stats.sr,
            o.stats.ael
        );
    }
    let proto = serde_json::to_string_pretty(p)?;
    let _ = writeln!(h, "</table><h2>Protocol</h2><pre>{}</pre></body></html>", esc(&proto));
    write_atomic(&dir.join("report.html"), h.as_bytes())?;
    Ok(())
}
