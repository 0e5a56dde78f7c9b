//! The verdict map (issue 12): the assessment over a grid of parameters the paper leaves
//! open, so the verdicts are shown with what they hang on. `--map NAME=v1,v2,...` (repeatable)
//! spans a grid; every (grid point, condition) is an independent closed loop, run in
//! parallel over `--jobs`. Output: a markdown table, an SVG (conditions × grid points, the
//! drag torque as colour, drag/clear as text and frame) and JSON.

use super::{AssessError, ConditionRun, ConditionSpec, Setup, Task, parse_setting};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// One axis of the grid: a parameter name and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub values: Vec<f64>,
}

/// The map of the rollback budget (docs/assessment.md, "Rollback budget"): the seal's shear
/// stiffness from the simple-shear estimate to three times it (stored rollback 0.235 →
/// 0.08 mm, across caliper practice's 0.08–0.2 mm) × the pad stiffness from half to twice
/// Table 1's (the rebound it must beat).
pub fn rollback_axes(setup: &Setup) -> Vec<Axis> {
    let kp = setup.hydraulics.pad_contact_stiffness;
    vec![
        Axis {
            name: "seal_shear_stiffness_factor".into(),
            values: vec![1.0, 1.5, 2.0, 3.0],
        },
        Axis {
            name: "pad_contact_stiffness".into(),
            values: vec![0.5 * kp, kp, 2.0 * kp],
        },
    ]
}

/// Parse `NAME=v1,v2,...` (values as `--set` takes them: numbers, or `floating`/`lumped`
/// for `caliper`).
pub fn parse_axis(arg: &str) -> Result<Axis, AssessError> {
    let (name, list) = arg
        .split_once('=')
        .ok_or_else(|| AssessError::Parameter(format!("--map '{arg}': expected NAME=v1,v2,...")))?;
    let mut out = Axis {
        name: String::new(),
        values: Vec::new(),
    };
    for v in list.split(',').filter(|v| !v.trim().is_empty()) {
        let (n, x) = parse_setting(&format!("{}={}", name.trim(), v.trim()))?;
        out.name = n;
        out.values.push(x);
    }
    if out.values.is_empty() {
        return Err(AssessError::Parameter(format!("--map '{arg}': no values")));
    }
    Ok(out)
}

/// The default map: the two least determined parameters (docs/assessment.md): the seal
/// squeeze over 10–25 % (practice 10–20 %, the paper's restoring force about 20 %) and the
/// pressure scale, the vehicle mass from an empty light van to the N1 maximum (or the pedal
/// ratio on the Table 5 pedal route).
pub fn default_axes(setup: &Setup) -> Vec<Axis> {
    let scale = if setup.vehicle.from_vehicle() {
        Axis {
            name: "vehicle_mass_kg".into(),
            values: vec![2000.0, 2750.0, 3500.0],
        }
    } else {
        Axis {
            name: "pedal_ratio".into(),
            values: vec![3.0, 4.0, 5.0],
        }
    };
    vec![
        Axis {
            name: "seal_squeeze".into(),
            values: vec![0.10, 0.15, 0.20, 0.25],
        },
        scale,
    ]
}

/// One grid point and its runs (in condition order).
#[derive(Debug)]
pub struct Point {
    /// (name, value) per axis.
    pub params: Vec<(String, f64)>,
    /// Every axis at the base setup's value.
    pub is_default: bool,
    pub runs: Vec<Result<ConditionRun, String>>,
}

/// The map: axes, the base setup's value on each, condition names and the points.
#[derive(Debug)]
pub struct VerdictMap {
    pub axes: Vec<Axis>,
    pub defaults: Vec<f64>,
    pub conditions: Vec<String>,
    pub points: Vec<Point>,
}

/// The grid points in axis order (the last axis varies fastest).
fn grid(axes: &[Axis]) -> Vec<Vec<f64>> {
    let mut pts: Vec<Vec<f64>> = vec![vec![]];
    for a in axes {
        pts = pts
            .into_iter()
            .flat_map(|p| {
                a.values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push(*v);
                    q
                })
            })
            .collect();
    }
    pts
}

/// Run the map: every grid point × condition through `run`, which runs a list of
/// (setup, condition) pairs and returns one result per pair in order (as
/// [`super::montecarlo::run`] takes it; the command passes its work queue with a progress bar).
pub fn run_map(
    setup: &Setup,
    specs: &[ConditionSpec],
    axes: &[Axis],
    run: impl FnOnce(&[Task]) -> Result<Vec<Result<ConditionRun, AssessError>>, AssessError>,
) -> Result<VerdictMap, AssessError> {
    let mut defaults = Vec::new();
    for a in axes {
        defaults.push(setup.value(&a.name).ok_or_else(|| {
            AssessError::Parameter(format!("--map: unknown parameter '{}'", a.name))
        })?);
    }
    let pts = grid(axes);
    // The cells run in-process (the models the FMUs wrap, equal to them bit for bit:
    // tests/cosim_fmu.rs) and keep no history: a cell is its end state.
    let mut base = setup.clone();
    base.backend = super::Backend::InProcess;
    base.run.record_every = u64::MAX;
    let mut setups = Vec::with_capacity(pts.len());
    for p in &pts {
        let mut s = base.clone();
        for (a, v) in axes.iter().zip(p) {
            s = s.with(&a.name, *v)?;
        }
        setups.push(s);
    }
    let tasks: Vec<Task> = setups
        .iter()
        .flat_map(|s| specs.iter().map(move |c| (s, c)))
        .collect();
    let mut results = run(&tasks)?.into_iter();
    let points = pts
        .iter()
        .map(|p| Point {
            params: axes.iter().map(|a| a.name.clone()).zip(p.clone()).collect(),
            is_default: p
                .iter()
                .zip(&defaults)
                .all(|(v, d)| (v - d).abs() <= 1e-12 * d.abs()),
            runs: (0..specs.len())
                .map(|_| {
                    results
                        .next()
                        .unwrap_or_else(|| Err(AssessError::Result("missing run".into())))
                        .map_err(|e| e.to_string())
                })
                .collect(),
        })
        .collect();
    Ok(VerdictMap {
        axes: axes.to_vec(),
        defaults,
        conditions: specs.iter().map(|s| s.condition.name.clone()).collect(),
        points,
    })
}

fn label(p: &Point) -> String {
    p.params
        .iter()
        .map(|(n, v)| format!("{n}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn cell_text(r: &Result<ConditionRun, String>) -> String {
    match r {
        Ok(r) => {
            let i = &r.indices;
            if i.verdict.drag {
                format!("DRAG ({}) {:.2} N·m", i.verdict.reason(), i.drag_torque_nm)
            } else {
                format!("clear {:.2} N·m", i.drag_torque_nm)
            }
        }
        // The start of the error; the full text is in the JSON's map.
        Err(e) => format!(
            "failed: {}",
            e.chars().take(90).collect::<String>().replace('|', "/")
        ),
    }
}

/// The map as a markdown section titled `title` (one row per grid point, defaults in bold),
/// its figure `svg_file` beside the report.
pub fn markdown(m: &VerdictMap, title: &str, svg_file: &str) -> String {
    let mut s = format!("## {title}\n\n");
    let defaults: Vec<String> = m
        .axes
        .iter()
        .zip(&m.defaults)
        .map(|(a, d)| format!("{}={d}", a.name))
        .collect();
    let _ = writeln!(
        s,
        "Each cell: verdict (criterion), steady drag torque, peak pressure. Built-in/`--set` \
         values: {} (**bold** row). ![{title}]({svg_file})\n",
        defaults.join(", ")
    );
    let _ = write!(s, "| grid point |");
    for c in &m.conditions {
        let _ = write!(s, " {c} |");
    }
    s.push_str("\n|---|");
    for _ in &m.conditions {
        s.push_str("---|");
    }
    s.push('\n');
    for p in &m.points {
        let l = label(p);
        let _ = write!(
            s,
            "| {} |",
            if p.is_default {
                format!("**{l}** (defaults)")
            } else {
                l
            }
        );
        for r in &p.runs {
            let peak = r
                .as_ref()
                .map(|r| format!(", {:.2} MPa", r.indices.peak_pressure_pa * 1e-6))
                .unwrap_or_default();
            let _ = write!(s, " {}{peak} |", cell_text(r));
        }
        s.push('\n');
    }
    s.push('\n');
    s
}

/// The map's colour scale of the drag torque, fitted to the cells' torques and always
/// holding the drag threshold: linear from the smallest torque (or 0) to 10 % above the
/// larger of the largest torque and the threshold; logarithmic when that spans more than
/// 50:1 (the paper's 2–112 N·m would otherwise leave every cell below 5 N·m alike). Below
/// the threshold pale yellow to orange, from it on red to dark red: the hue says the side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueScale {
    /// Ends of the scale [N·m].
    pub lo_nm: f64,
    pub hi_nm: f64,
    /// Drag threshold [N·m].
    pub threshold_nm: f64,
    pub log: bool,
}

impl TorqueScale {
    pub fn fit(torques_nm: impl Iterator<Item = f64>, threshold_nm: f64) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for t in torques_nm.filter(|t| t.is_finite()) {
            lo = lo.min(t.max(0.0));
            hi = hi.max(t);
        }
        if lo > hi {
            (lo, hi) = (0.0, threshold_nm);
        }
        let hi = hi.max(threshold_nm) * 1.1;
        let lo = lo.min(threshold_nm);
        if lo > 0.0 && hi / lo > 50.0 {
            Self {
                lo_nm: lo,
                hi_nm: hi,
                threshold_nm,
                log: true,
            }
        } else {
            Self {
                lo_nm: if lo < 0.5 * threshold_nm {
                    0.0
                } else {
                    lo * 0.9
                },
                hi_nm: hi,
                threshold_nm,
                log: false,
            }
        }
    }

    /// Position of a torque on the scale, 0..1.
    pub fn position(&self, t_nm: f64) -> f64 {
        let x = if self.log {
            let t = t_nm.max(self.lo_nm);
            (t / self.lo_nm).ln() / (self.hi_nm / self.lo_nm).ln()
        } else {
            (t_nm - self.lo_nm) / (self.hi_nm - self.lo_nm)
        };
        x.clamp(0.0, 1.0)
    }

    /// The fill of a cell with this torque.
    pub fn colour(&self, t_nm: f64) -> String {
        let x = self.position(t_nm);
        let xt = self.position(self.threshold_nm);
        let lerp = |a: [f64; 3], b: [f64; 3], f: f64| {
            let f = f.clamp(0.0, 1.0);
            let c = |k: usize| (a[k] + (b[k] - a[k]) * f).round() as u8;
            format!("#{:02x}{:02x}{:02x}", c(0), c(1), c(2))
        };
        if t_nm >= self.threshold_nm {
            let f = if xt < 1.0 { (x - xt) / (1.0 - xt) } else { 0.0 };
            lerp([227.0, 74.0, 51.0], [103.0, 0.0, 13.0], f)
        } else {
            let f = if xt > 0.0 { x / xt } else { 0.0 };
            lerp([255.0, 250.0, 220.0], [247.0, 152.0, 56.0], f)
        }
    }
}

/// A horizontal colour bar of `scale` at (x, y), `w` px wide, with ticks and the threshold
/// marked (`class="threshold"`, its torque in `data-value`).
fn colour_bar(s: &mut String, scale: &TorqueScale, x: f64, y: f64, w: f64) {
    let n = 60;
    for k in 0..n {
        let f0 = k as f64 / n as f64;
        let t = scale.torque_at((k as f64 + 0.5) / n as f64);
        let _ = writeln!(
            s,
            "<rect x=\"{:.1}\" y=\"{y}\" width=\"{:.2}\" height=\"14\" fill=\"{}\"/>",
            x + f0 * w,
            w / n as f64 + 0.3,
            scale.colour(t)
        );
    }
    let _ = writeln!(
        s,
        "<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"14\" fill=\"none\" stroke=\"#666\"/>"
    );
    let ticks: Vec<f64> = if scale.log {
        let mut v = Vec::new();
        let mut d = 10f64.powf(scale.lo_nm.log10().floor());
        while d <= scale.hi_nm {
            for m in [1.0, 2.0, 5.0] {
                let t = m * d;
                if t >= scale.lo_nm && t <= scale.hi_nm {
                    v.push(t);
                }
            }
            d *= 10.0;
        }
        v
    } else {
        let step = super::chart::tick_step(scale.hi_nm - scale.lo_nm, 6.0);
        let mut v = Vec::new();
        let mut t = (scale.lo_nm / step).ceil() * step;
        while t <= scale.hi_nm + 1e-9 {
            v.push(t);
            t += step;
        }
        v
    };
    for t in ticks {
        let px = x + scale.position(t) * w;
        let _ = writeln!(
            s,
            "<line x1=\"{px:.1}\" y1=\"{}\" x2=\"{px:.1}\" y2=\"{}\" stroke=\"#666\"/><text x=\"{px:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            y + 14.0,
            y + 18.0,
            y + 30.0,
            super::chart::fmt_tick(t, if scale.log { t } else { 0.1 })
        );
    }
    let px = x + scale.position(scale.threshold_nm) * w;
    let _ = writeln!(
        s,
        "<line class=\"threshold\" data-value=\"{}\" x1=\"{px:.2}\" y1=\"{}\" x2=\"{px:.2}\" y2=\"{}\" stroke=\"black\" stroke-width=\"2.5\"/>\
         <text x=\"{px:.1}\" y=\"{}\" text-anchor=\"middle\" font-weight=\"bold\">{} N·m: drag threshold</text>",
        scale.threshold_nm,
        y - 4.0,
        y + 18.0,
        y - 7.0,
        scale.threshold_nm
    );
}

impl TorqueScale {
    /// The torque at a position 0..1 of the scale (inverse of [`Self::position`]).
    pub fn torque_at(&self, x: f64) -> f64 {
        if self.log {
            self.lo_nm * (self.hi_nm / self.lo_nm).powf(x)
        } else {
            self.lo_nm + x * (self.hi_nm - self.lo_nm)
        }
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The map as SVG under `title`: a column per grid point, a row per condition.
pub fn svg(m: &VerdictMap, title: &str, threshold_nm: f64) -> String {
    let (cw, ch, left, top) = (100.0, 56.0, 130.0, 120.0);
    let w = (left + cw * m.points.len() as f64 + 20.0).max(700.0);
    let h = top + ch * m.conditions.len() as f64 + 120.0;
    let scale = TorqueScale::fit(
        m.points
            .iter()
            .flat_map(|p| p.runs.iter())
            .filter_map(|r| r.as_ref().ok())
            .map(|r| r.indices.drag_torque_nm),
        threshold_nm,
    );
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n\
         <text x=\"10\" y=\"18\" font-size=\"14\">{} (drag: thick frame; steady drag torque as colour)</text>\n",
        esc(title)
    );
    for (k, p) in m.points.iter().enumerate() {
        let x = left + cw * k as f64;
        for (j, (_, v)) in p.params.iter().enumerate() {
            let _ = writeln!(
                s,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\"{}>{v}</text>",
                x + cw / 2.0,
                top - 40.0 + 14.0 * j as f64,
                if p.is_default {
                    " font-weight=\"bold\""
                } else {
                    ""
                },
            );
        }
        if p.is_default {
            let _ = writeln!(
                s,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-weight=\"bold\">(defaults)</text>",
                x + cw / 2.0,
                top - 54.0
            );
        }
        for (i, r) in p.runs.iter().enumerate() {
            let y = top + ch * i as f64;
            let (fill, line1, line2, drag) = match r {
                Ok(r) => {
                    let t = r.indices.drag_torque_nm;
                    let v = &r.indices.verdict;
                    (
                        scale.colour(t),
                        if v.drag {
                            "DRAG".to_string()
                        } else {
                            "clear".to_string()
                        },
                        format!("{t:.2} N·m"),
                        v.drag,
                    )
                }
                Err(_) => ("#dddddd".into(), "failed".into(), String::new(), false),
            };
            let _ = writeln!(
                s,
                "<rect class=\"cell\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{fill}\" stroke=\"black\" stroke-width=\"{}\"{}/>",
                x + 2.0,
                y + 2.0,
                cw - 4.0,
                ch - 4.0,
                if drag { 3.5 } else { 0.5 },
                if p.is_default {
                    " stroke-dasharray=\"6,2\""
                } else {
                    ""
                }
            );
            let _ = writeln!(
                s,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-weight=\"bold\">{line1}</text>\
                 <text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{line2}</text>",
                x + cw / 2.0,
                y + ch / 2.0 - 3.0,
                x + cw / 2.0,
                y + ch / 2.0 + 12.0
            );
        }
    }
    // The axis names head the rows of values above the columns.
    for (j, a) in m.axes.iter().enumerate() {
        let _ = writeln!(
            s,
            "<text x=\"10\" y=\"{}\" font-style=\"italic\">{}</text>",
            top - 40.0 + 14.0 * j as f64,
            esc(&a.name)
        );
    }
    for (i, c) in m.conditions.iter().enumerate() {
        let _ = writeln!(
            s,
            "<text x=\"10\" y=\"{}\">{}</text>",
            top + ch * i as f64 + ch / 2.0 + 4.0,
            esc(c)
        );
    }
    let bar_y = top + ch * m.conditions.len() as f64 + 40.0;
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"{}\">steady drag torque [N·m], {} scale</text>",
        bar_y + 11.0,
        if scale.log { "log" } else { "linear" }
    );
    colour_bar(&mut s, &scale, 260.0, bar_y, 400.0);
    let _ = writeln!(
        s,
        "<text x=\"10\" y=\"{}\">thick frame: drag by the deciding criterion (under 5 N·m a cell drags by its piston advance,</text>\n\
         <text x=\"10\" y=\"{}\">runout or pad contact, as --criterion selects); dashed frame: built-in defaults</text>\n</svg>",
        h - 26.0,
        h - 10.0
    );
    s
}

/// One grid point of `--json`.
#[derive(Debug, serde::Serialize)]
pub struct JsonPoint<'a> {
    pub params: BTreeMap<&'a str, f64>,
    pub is_default: bool,
    pub conditions: Vec<JsonCell<'a>>,
}

/// One condition at a grid point: its row, or the error of a failed run.
#[derive(Debug, serde::Serialize)]
#[serde(untagged)]
pub enum JsonCell<'a> {
    Run(super::JsonRow<'a>),
    Failed { name: &'a str, error: &'a str },
}

/// The map's `--json` points.
pub fn json_points(m: &VerdictMap) -> Vec<JsonPoint<'_>> {
    m.points
        .iter()
        .map(|p| JsonPoint {
            params: p.params.iter().map(|(n, v)| (n.as_str(), *v)).collect(),
            is_default: p.is_default,
            conditions: p
                .runs
                .iter()
                .zip(&m.conditions)
                .map(|(r, name)| match r {
                    Ok(r) => JsonCell::Run(super::JsonRow::of(r)),
                    Err(e) => JsonCell::Failed {
                        name: name.as_str(),
                        error: e.as_str(),
                    },
                })
                .collect(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_numbers_and_caliper_names() {
        let a = parse_axis("seal_squeeze=0.1,0.15, 0.2").unwrap();
        assert_eq!(a.name, "seal_squeeze");
        assert_eq!(a.values, vec![0.1, 0.15, 0.2]);
        let c = parse_axis("caliper=floating,lumped").unwrap();
        assert_eq!(c.name, "caliper_layout");
        assert_eq!(c.values, vec![0.0, 1.0]);
        assert!(parse_axis("seal_squeeze").is_err());
        assert!(parse_axis("seal_squeeze=").is_err());
        assert!(parse_axis("seal_squeeze=a").is_err());
    }

    #[test]
    fn grid_is_the_cartesian_product_last_axis_fastest() {
        let g = grid(&[
            Axis {
                name: "a".into(),
                values: vec![1.0, 2.0],
            },
            Axis {
                name: "b".into(),
                values: vec![3.0, 4.0, 5.0],
            },
        ]);
        assert_eq!(g.len(), 6);
        assert_eq!(g[0], vec![1.0, 3.0]);
        assert_eq!(g[2], vec![1.0, 5.0]);
        assert_eq!(g[3], vec![2.0, 3.0]);
    }

    /// The assessment's torques (0.3–4.8 N·m) get distinct colours, the threshold stays on
    /// the scale, and the hue changes side at 5 N·m.
    #[test]
    fn torque_scale_fits_the_data_and_holds_the_threshold() {
        let s = TorqueScale::fit([0.29, 0.52, 3.79, 4.8].into_iter(), 5.0);
        assert!(!s.log);
        assert!(s.hi_nm >= 5.0 && s.lo_nm <= 0.29);
        let rgb = |c: String| {
            let v = u32::from_str_radix(&c[1..], 16).unwrap();
            [(v >> 16) as f64, ((v >> 8) & 255) as f64, (v & 255) as f64]
        };
        let (a, b) = (rgb(s.colour(0.3)), rgb(s.colour(4.8)));
        let dist = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        assert!(dist > 80.0, "0.3 and 4.8 N·m too alike: {a:?} {b:?}");
        // Below the threshold the green channel stays high (yellow/orange), above it drops.
        assert!(rgb(s.colour(4.99))[1] > 120.0 && rgb(s.colour(5.0))[1] < 100.0);
        // Wide data: log scale, ends at the data.
        let l = TorqueScale::fit([0.3, 112.0].into_iter(), 5.0);
        assert!(l.log && l.lo_nm == 0.3 && l.hi_nm > 112.0);
        assert!((l.torque_at(l.position(5.0)) - 5.0).abs() < 1e-9);
    }

    #[test]
    fn colour_bar_marks_the_threshold_at_its_torque() {
        let scale = TorqueScale::fit([0.3, 4.8].into_iter(), 5.0);
        let mut s = String::new();
        colour_bar(&mut s, &scale, 260.0, 10.0, 400.0);
        let line = s
            .lines()
            .find(|l| l.contains("class=\"threshold\""))
            .unwrap();
        assert_eq!(crate::assess::chart::attr(line, "data-value"), Some(5.0));
        let x = crate::assess::chart::attr(line, "x1").unwrap();
        assert!(
            (x - (260.0 + 400.0 * 5.0 / scale.hi_nm)).abs() < 0.01,
            "{x}"
        );
    }
}
