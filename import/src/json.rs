//! The JSON stroke log (`motion-doodles.strokes`, version 1) and Quick, Draw! raw drawings.

use crate::budget::Budget;
use crate::error::ImportError;
use crate::jpath::JPath;
use crate::layers;
use crate::options::Options;
use crate::sketch::{
    ArcMode, Color, Format, Layer, LayerSource, ModeKey, Point, Sketch, Source, Stroke, StrokeStyle, Timing,
    MAX_MODE_KEYS, MAX_TIME_MS,
};
use glam::DVec2;
use serde_json::Value;

/// The `format` value of a stroke log.
pub const FORMAT_NAME: &str = "motion-doodles.strokes";
/// The stroke-log version this importer reads.
pub const VERSION: u64 = 1;
/// Default stroke width, px.
pub const DEFAULT_WIDTH: f64 = 2.0;

/// Which JSON shape a document is.
pub(crate) enum Kind<'v> {
    StrokeLog(&'v Value),
    QuickDraw(&'v Value),
}

/// Reads the first JSON value of `bytes` and tells which of our shapes it is.
pub(crate) fn parse(bytes: &[u8], opts: &Options) -> Result<Sketch, ImportError> {
    let mut stream = serde_json::Deserializer::from_slice(bytes).into_iter::<Value>();
    let first = match stream.next() {
        Some(Ok(v)) => v,
        Some(Err(e)) => return Err(syntax(&e)),
        None => return Err(ImportError::UnknownFormat("the file holds no JSON value".into())),
    };
    let rest_is_blank = bytes[stream.byte_offset()..].iter().all(u8::is_ascii_whitespace);
    match classify(&first)? {
        Kind::StrokeLog(v) => {
            if !rest_is_blank {
                let at = stream.byte_offset();
                return Err(ImportError::Json {
                    path: "(document)".into(),
                    message: format!("unexpected data after the JSON document at byte {at}"),
                });
            }
            stroke_log(v, opts)
        }
        Kind::QuickDraw(v) => {
            let mut sketch_warnings = Vec::new();
            if !rest_is_blank {
                sketch_warnings.push("the file holds more than one drawing; only the first is read".into());
            }
            quick_draw(v, opts, sketch_warnings)
        }
    }
}

fn syntax(e: &serde_json::Error) -> ImportError {
    let msg = e.to_string();
    // serde_json appends " at line L column C"; put the place first, as every error here does.
    let message = msg.split(" at line ").next().unwrap_or(&msg).to_string();
    ImportError::Json { path: format!("line {} column {}", e.line(), e.column()), message }
}

pub(crate) fn classify(v: &Value) -> Result<Kind<'_>, ImportError> {
    let Some(obj) = v.as_object() else {
        return Err(ImportError::UnknownFormat("a JSON document that is not an object".into()));
    };
    if obj.contains_key("format") {
        Ok(Kind::StrokeLog(v))
    } else if obj.contains_key("drawing") {
        Ok(Kind::QuickDraw(v))
    } else {
        Err(ImportError::UnknownFormat("a JSON object with neither \"format\" nor \"drawing\"".into()))
    }
}

fn stroke_log(v: &Value, opts: &Options) -> Result<Sketch, ImportError> {
    let root = JPath::ROOT;
    let obj = root.object(v)?;
    let p_format = root.key("format");
    let format = p_format.string(&obj["format"])?;
    if format != FORMAT_NAME {
        return Err(p_format.error(format!("expected \"{FORMAT_NAME}\", found \"{format}\"")));
    }
    let p_version = root.key("version");
    let version = obj.get("version").ok_or_else(|| p_version.error("missing"))?;
    match version.as_u64() {
        Some(VERSION) => {}
        Some(n) => {
            return Err(
                p_version.error(format!("version {n} is not supported (this tool reads version {VERSION})"))
            )
        }
        None => return Err(p_version.expected("a whole number", version)),
    }
    let canvas = match obj.get("canvas") {
        None | Some(Value::Null) => None,
        Some(c) => {
            let p = root.key("canvas");
            let co = p.object(c)?;
            let dim = |k: &'static str| -> Result<f64, ImportError> {
                let pk = p.key(k);
                let v = co.get(k).ok_or_else(|| pk.error("missing"))?;
                let x = pk.number(v)?;
                if x > 0.0 {
                    Ok(x)
                } else {
                    Err(pk.error(format!("{x} is not a positive size")))
                }
            };
            Some(DVec2::new(dim("width")?, dim("height")?))
        }
    };
    let ground_y = match obj.get("ground_y") {
        None | Some(Value::Null) => None,
        Some(g) => Some(root.key("ground_y").number(g)?),
    };
    let p_strokes = root.key("strokes");
    let strokes_v = obj.get("strokes").ok_or_else(|| p_strokes.error("missing"))?;
    let strokes_v = p_strokes.array(strokes_v)?;
    let mut budget = Budget::new(opts);
    budget.strokes(strokes_v.len())?;

    struct Raw {
        points: Vec<Point>,
        layer: Option<Layer>,
        color: Color,
        width: f64,
    }
    let mut raws = Vec::with_capacity(strokes_v.len());
    for (i, sv) in strokes_v.iter().enumerate() {
        let ps = p_strokes.index(i);
        let so = ps.object(sv)?;
        let layer = match so.get("layer") {
            None | Some(Value::Null) => None,
            Some(l) => {
                let pl = ps.key("layer");
                let name = pl.string(l)?;
                Some(Layer::from_name(name).ok_or_else(|| {
                    pl.error(format!(
                        "unknown layer \"{name}\" (expected skeleton, annotation, foreground, \
                         background, water or motion)"
                    ))
                })?)
            }
        };
        let color = match so.get("color") {
            None | Some(Value::Null) => Color::BLACK,
            Some(c) => {
                let pc = ps.key("color");
                let text = pc.string(c)?;
                Color::from_css(text).ok_or_else(|| {
                    pc.error(format!("\"{text}\" is not a CSS colour (#rgb, #rrggbb or a name)"))
                })?
            }
        };
        let width = match so.get("width") {
            None | Some(Value::Null) => DEFAULT_WIDTH,
            Some(w) => {
                let pw = ps.key("width");
                let x = pw.number(w)?;
                if x < 0.0 {
                    return Err(pw.error(format!("width {x} is negative")));
                }
                x
            }
        };
        let pp = ps.key("points");
        let pts_v = so.get("points").ok_or_else(|| pp.error("missing"))?;
        let pts_v = pp.array(pts_v)?;
        budget.points(pts_v.len(), &ps)?;
        let mut points = Vec::with_capacity(pts_v.len());
        for (j, pv) in pts_v.iter().enumerate() {
            let pj = pp.index(j);
            let arr = pj.array(pv)?;
            if !(3..=4).contains(&arr.len()) {
                return Err(pj.error(format!(
                    "expected [x, y, t] or [x, y, t, pressure], found {} numbers",
                    arr.len()
                )));
            }
            let x = pj.index(0).number(&arr[0])?;
            let y = pj.index(1).number(&arr[1])?;
            let pt = pj.index(2);
            let t = pt.number(&arr[2])?;
            if let Some(prev) = points.last().map(|p: &Point| p.t) {
                if t < prev {
                    return Err(pt.error(format!("time {t} ms is before the previous point's {prev} ms")));
                }
            }
            let pressure = match arr.get(3) {
                None => None,
                Some(pv) => {
                    let pr = pj.index(3);
                    let value = pr.number(pv)?;
                    if !(0.0..=1.0).contains(&value) {
                        return Err(pr.error(format!("pressure {value} is outside 0..1")));
                    }
                    Some(value as f32)
                }
            };
            points.push(Point { pos: DVec2::new(x, y), t, pressure });
        }
        if points.is_empty() {
            return Err(pp.error("the stroke has no points"));
        }
        raws.push(Raw { points, layer, color, width });
    }
    let sources: Vec<Source> = (0..raws.len()).map(Source::JsonStroke).collect();
    let explicit: Vec<Option<Layer>> = raws.iter().map(|r| r.layer).collect();
    let (layers, layer_source) = layers::resolve(&explicit, &sources)?;
    let mut strokes = Vec::with_capacity(raws.len());
    for ((raw, layer), source) in raws.into_iter().zip(layers).zip(sources) {
        let style = StrokeStyle {
            layer,
            color: raw.color,
            width: raw.width,
            closed: false,
            filled: false,
            timing: Timing::Recorded,
        };
        let stroke = Stroke::new(raw.points, vec![], style, source.clone())
            .map_err(|error| ImportError::Stroke { stroke: source, error })?;
        strokes.push(stroke);
    }
    let modes = modes(obj, &root)?;
    Ok(Sketch::with_source(Format::Json, canvas, ground_y, strokes, vec![], layer_source)?
        .with_modes(modes)?)
}

/// The mode key's presses: `"modes": [{"t": ms, "read": "step" | "jump"}, …]`.
fn modes(obj: &serde_json::Map<String, Value>, root: &JPath<'_>) -> Result<Vec<ModeKey>, ImportError> {
    let pm = root.key("modes");
    let list = match obj.get("modes") {
        None | Some(Value::Null) => return Ok(Vec::new()),
        Some(v) => pm.array(v)?,
    };
    if list.len() > MAX_MODE_KEYS {
        return Err(pm.error(format!("{} mode key presses, over the limit of {MAX_MODE_KEYS}", list.len())));
    }
    list.iter()
        .enumerate()
        .map(|(i, m)| {
            let pi = pm.index(i);
            let o = pi.object(m)?;
            let pt = pi.key("t");
            let t = pt.number(o.get("t").ok_or_else(|| pt.error("missing"))?)?;
            if t.abs() > MAX_TIME_MS {
                return Err(pt.error(format!("{t:e} is not a time in ms within {MAX_TIME_MS:e}")));
            }
            let pr = pi.key("read");
            let read = match pr.string(o.get("read").ok_or_else(|| pr.error("missing"))?)? {
                "step" => ArcMode::Step,
                "jump" => ArcMode::Jump,
                other => return Err(pr.error(format!("\"{other}\" is not \"step\" or \"jump\""))),
            };
            Ok(ModeKey { t, read })
        })
        .collect()
}

fn quick_draw(v: &Value, opts: &Options, mut warnings: Vec<String>) -> Result<Sketch, ImportError> {
    let root = JPath::ROOT;
    let obj = root.object(v)?;
    let pd = root.key("drawing");
    let drawing = pd.array(&obj["drawing"])?;
    let mut budget = Budget::new(opts);
    budget.strokes(drawing.len())?;
    let mut point_lists = Vec::with_capacity(drawing.len());
    let mut untimed = false;
    for (i, sv) in drawing.iter().enumerate() {
        let ps = pd.index(i);
        let arrays = ps.array(sv)?;
        if !(2..=3).contains(&arrays.len()) {
            return Err(
                ps.error(format!("expected [xs, ys, ts] (the raw format), found {} arrays", arrays.len()))
            );
        }
        let mut cols: Vec<Vec<f64>> = Vec::with_capacity(3);
        for (k, col) in arrays.iter().enumerate() {
            let pk = ps.index(k);
            let vals = pk.array(col)?;
            budget.check_stroke_points(vals.len(), &ps)?;
            let nums =
                vals.iter().enumerate().map(|(j, x)| pk.index(j).number(x)).collect::<Result<Vec<_>, _>>()?;
            cols.push(nums);
        }
        let n = cols[0].len();
        for (k, name) in [(1, "y"), (2, "t")] {
            if let Some(c) = cols.get(k) {
                if c.len() != n {
                    return Err(ps.error(format!("{} x values but {} {name} values", n, c.len())));
                }
            }
        }
        if n == 0 {
            return Err(ps.error("the stroke has no points"));
        }
        budget.points(n, &ps)?;
        untimed |= cols.len() == 2;
        point_lists.push(cols);
    }
    // The simplified Quick, Draw! format has no times: draw at constant speed like SVG.
    let timing = if untimed { Timing::Synthetic } else { Timing::Recorded };
    if untimed {
        warnings.push(
            "the drawing has no times (the simplified Quick, Draw! format); motion timing is \
             synthetic, not from the sketch"
                .into(),
        );
    }
    let layers = layers::order_rule(point_lists.len());
    let mut strokes = Vec::with_capacity(point_lists.len());
    let mut cursor = 0.0;
    for (i, (cols, layer)) in point_lists.into_iter().zip(layers).enumerate() {
        let source = Source::QuickDrawStroke(i);
        let mut points: Vec<Point> = (0..cols[0].len())
            .map(|j| Point::new(cols[0][j], cols[1][j], cols.get(2).map_or(0.0, |t| t[j])))
            .collect();
        if untimed {
            cursor = crate::timing::constant_speed(&mut points, &[], cursor, opts) + opts.synthetic_pause_ms;
        } else if let Some(j) = points.windows(2).position(|w| w[1].t < w[0].t) {
            return Err(pd.index(i).index(2).index(j + 1).error(format!(
                "time {} ms is before the previous point's {} ms",
                points[j + 1].t,
                points[j].t
            )));
        }
        let style = StrokeStyle {
            layer,
            color: Color::BLACK,
            width: DEFAULT_WIDTH,
            closed: false,
            filled: false,
            timing,
        };
        let stroke = Stroke::new(points, vec![], style, source.clone())
            .map_err(|error| ImportError::Stroke { stroke: source, error })?;
        strokes.push(stroke);
    }
    Ok(Sketch::with_source(Format::QuickDraw, None, None, strokes, warnings, LayerSource::OrderRule)?)
}
