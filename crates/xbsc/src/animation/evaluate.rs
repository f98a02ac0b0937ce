//! A scene at a time: a pure function of the scene and the time, so that a frame rendered
//! alone is the frame of the whole sequence.
//!
//! 1. The property tracks edit the rest shape, in order; markings whose parent (or an
//!    ancestor) was edited follow it ([`crate::deform::follow_parents`]), with their own edits
//!    kept.
//! 2. The deformation tracks deform the result, in order, each as `xbsc deform` does with the
//!    factor of that time: every stroke keeps the area it has as edited at that time, and
//!    markings follow.
//!
//! Coherent annealing: a track with `"method": "anneal"` first solves exactly (the exact
//! solution depends continuously on the factor), then anneals from there with a random stream
//! derived from the track's seed, the track's index and the frame's time, never shared with
//! another frame. A small change of factor so gives a small change of radii, with no flicker,
//! and any frame can be computed alone. Annealing from the exact solution only refines it;
//! the paper's exploration of other shapes of the same area would differ from frame to frame
//! and flicker, which is what this avoids.

use std::collections::{HashMap, HashSet};
use std::fmt;

use super::interpolate::sample;
use super::model::{
    Animation, DeformTrack, PointField, Property, PropertyKeys, PropertyTrack, Track,
};
use crate::deform::rng::SplitMix64;
use crate::deform::{
    follow_parents, restore_area, AnnealOptions, AreaMeasure, DeformOptions, DeformPlan, Method,
    SceneConstraints, Selection, Squash, StrokeReport,
};
use crate::scene::{Cap, Scene};

/// A scene at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Seconds.
    pub time: f64,
    /// The scene as it is at that time, without an animation.
    pub scene: Scene,
    /// One report per deformed stroke, track by track.
    pub reports: Vec<StrokeReport>,
    /// The factor of each deformation track at that time, in track order.
    pub factors: Vec<f64>,
}

impl Frame {
    /// The largest relative area error of the deformed strokes (0 without deformation).
    pub fn largest_relative_error(&self) -> f64 {
        self.reports
            .iter()
            .map(|report| report.relative_error)
            .fold(0.0, f64::max)
    }
}

/// Why a scene could not be computed at a time: where (a field path of the scene, empty for
/// the whole) and what.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationError {
    pub time: f64,
    pub path: String,
    pub message: String,
}

impl fmt::Display for AnimationError {
    /// `at 0.5 s: animation.tracks[0]: message`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at {} s: ", self.time)?;
        if !self.path.is_empty() {
            write!(f, "{}: ", self.path)?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for AnimationError {}

/// The scene without its animation: what every frame starts from.
pub fn rest_scene(scene: &Scene) -> Scene {
    Scene {
        canvas: scene.canvas.clone(),
        strokes: scene.strokes.clone(),
        animation: None,
    }
}

/// `scene` at time `t` seconds (see the module docs). A scene without an animation is the
/// same at every time. The scene is validated first; a value that a track takes out of the
/// format's range (an overshooting easing taking a radius below 0) is an error naming the
/// time and the field.
pub fn scene_at(scene: &Scene, t: f64) -> Result<Frame, AnimationError> {
    let fail = |path: String, message: String| AnimationError {
        time: t,
        path,
        message,
    };
    if !t.is_finite() {
        return Err(fail(
            String::new(),
            format!("the time must be a finite number of seconds, got {t}"),
        ));
    }
    if let Err(errors) = scene.validate() {
        return Err(fail(
            String::new(),
            format!("the scene is not valid: {errors}"),
        ));
    }
    let rest = rest_scene(scene);
    let Some(animation) = &scene.animation else {
        return Ok(Frame {
            time: t,
            scene: rest,
            reports: Vec::new(),
            factors: Vec::new(),
        });
    };
    let edited = edit(&rest, animation, t).map_err(|(path, message)| fail(path, message))?;
    let mut frame = Frame {
        time: t,
        scene: edited,
        reports: Vec::new(),
        factors: Vec::new(),
    };
    for (index, track) in animation.tracks.iter().enumerate() {
        if let Track::Deform(track) = track {
            deform(&mut frame, track, index)
                .map_err(|message| fail(format!("animation.tracks[{index}]"), message))?;
        }
    }
    Ok(frame)
}

/// The rest shape with every property track applied at `t`, markings following; on error the
/// path and message.
fn edit(rest: &Scene, animation: &Animation, t: f64) -> Result<Scene, (String, String)> {
    let property_tracks: Vec<&PropertyTrack> = animation
        .tracks
        .iter()
        .filter_map(|track| match track {
            Track::Property(track) => Some(track),
            Track::Deform(_) => None,
        })
        .collect();
    if property_tracks.is_empty() {
        return Ok(rest.clone());
    }
    // `before`: the markings' own edits on the rest shape of their parents, to bind them;
    // `edited`: every edit.
    let mut before = rest.clone();
    let mut edited = rest.clone();
    let mut index_of: HashMap<&str, usize> = HashMap::with_capacity(rest.strokes.len());
    for (i, stroke) in rest.strokes.iter().enumerate() {
        index_of.entry(stroke.id.as_str()).or_insert(i);
    }
    for track in &property_tracks {
        let Some(&i) = index_of.get(track.stroke.as_str()) else {
            continue; // validation rules it out
        };
        apply(&mut edited.strokes[i], track, t);
        if before.strokes[i].parent.is_some() {
            apply(&mut before.strokes[i], track, t);
        }
    }
    let edited_ids: HashSet<&str> = property_tracks.iter().map(|t| t.stroke.as_str()).collect();
    let parents = rest.parent_indices();
    // Whether a stroke has an edited ancestor, each stroke's answer computed once.
    let mut moves: Vec<Option<bool>> = vec![None; rest.strokes.len()];
    let mut chain = Vec::new();
    for start in 0..rest.strokes.len() {
        let mut current = start;
        let answer = loop {
            if let Some(known) = moves[current] {
                break known;
            }
            let Some(parent) = parents[current] else {
                break false;
            };
            chain.push(current);
            if edited_ids.contains(rest.strokes[parent].id.as_str()) {
                break true;
            }
            if chain.len() > parents.len() {
                break false; // a cycle, which validation rules out
            }
            current = parent;
        };
        for index in chain.drain(..) {
            moves[index] = Some(answer);
        }
        moves[start].get_or_insert(answer);
    }
    let moves_with_edit = |i: usize| moves[i] == Some(true) && parents[i].is_some();
    let follow: Vec<&str> = (0..rest.strokes.len())
        .filter(|&i| moves_with_edit(i))
        .map(|i| rest.strokes[i].id.as_str())
        .collect();
    let edited = if follow.is_empty() {
        edited
    } else {
        follow_parents(&before, &edited, &follow).map_err(|e| {
            (
                "animation".to_owned(),
                format!("a marking cannot follow its edited parent: {e}"),
            )
        })?
    };
    if let Err(errors) = edited.validate() {
        let first = &errors.errors()[0];
        return Err((
            first.path.clone(),
            format!(
                "the property tracks take it out of range: {}",
                first.message
            ),
        ));
    }
    Ok(edited)
}

/// Sets the property of `track` on `stroke` to its value at `t`.
fn apply(stroke: &mut crate::scene::Stroke, track: &PropertyTrack, t: f64) {
    match (&track.keys, track.property) {
        (PropertyKeys::Number(keys), Property::Point { index, field }) => {
            let (Some(value), Some(point)) = (sample(keys, t), stroke.points.get_mut(index)) else {
                return;
            };
            match field {
                PointField::X => point.x = value,
                PointField::Y => point.y = value,
                PointField::R1 => point.r[0] = value,
                PointField::R2 => point.r[1] = value,
                // Colour properties have colour keys (the reader makes sure of it).
                PointField::Color1 | PointField::Color2 => {}
            }
        }
        (PropertyKeys::Color(keys), Property::Point { index, field }) => {
            let (Some(value), Some(point)) = (sample(keys, t), stroke.points.get_mut(index)) else {
                return;
            };
            match field {
                PointField::Color1 => point.color[0] = value,
                PointField::Color2 => point.color[1] = value,
                _ => {}
            }
        }
        (PropertyKeys::Number(keys), Property::CapLength(end)) => {
            let cap = match end {
                super::model::CapEnd::Start => &mut stroke.caps.start,
                super::model::CapEnd::End => &mut stroke.caps.end,
            };
            if let (Some(value), Cap::Point { length }) = (sample(keys, t), cap) {
                *length = value;
            }
        }
        (PropertyKeys::Color(_), Property::CapLength(_)) => {}
    }
}

/// The random stream of an annealing track at one frame: SplitMix64 of the seed, mixed with
/// the track's index and the bits of the time (`-0.0` taken as `0.0`), so that each frame has
/// its own stream and computing a frame alone gives the same stream.
pub fn frame_seed(seed: u64, track: usize, t: f64) -> u64 {
    let time_bits = (t + 0.0).to_bits();
    let mut mix = SplitMix64::new(seed ^ (track as u64).rotate_left(32));
    let first = mix.next_u64();
    SplitMix64::new(first ^ time_bits).next_u64()
}

fn deform(frame: &mut Frame, track: &DeformTrack, index: usize) -> Result<(), String> {
    let t = frame.time;
    let factor = sample(&track.keys, t).ok_or("the track has no keys")?;
    let mut squash = Squash::new(factor)
        .with_axis(track.axis)
        .with_mode(track.mode);
    if let Some(pivot) = track.pivot {
        squash = squash.with_pivot(pivot);
    }
    let mut constraints = SceneConstraints::default();
    for lock in &track.locks {
        constraints.lock_radius(&lock.stroke, lock.point, lock.side);
    }
    for fix in &track.fixes {
        constraints.fix_point(&fix.stroke, fix.point);
    }
    let area = AreaMeasure::new(track.area);
    let exact = DeformOptions {
        method: Method::default(),
        area,
    };
    let at = |e: crate::deform::DeformError| format!("factor {factor}: {e}");
    let plan = DeformPlan::new(
        &frame.scene,
        &Selection::Strokes(track.strokes.clone()),
        &constraints,
    )
    .map_err(at)?;
    let mut deformed = plan.apply(&squash, &exact).map_err(at)?;
    if let Method::Anneal(settings) = track.method {
        let options = DeformOptions {
            method: Method::Anneal(AnnealOptions {
                seed: frame_seed(settings.seed, index, t),
                ..settings
            }),
            area,
        };
        for report in &mut deformed.reports {
            let Some(stroke) = deformed
                .scene
                .strokes
                .iter_mut()
                .find(|s| s.id == report.stroke)
            else {
                continue;
            };
            let target = report.area_before;
            *report = restore_area(stroke, target, &constraints.get(&report.stroke), &options)
                .map_err(at)?;
        }
        plan.follow_markings(&mut deformed.scene).map_err(at)?;
    }
    frame.scene = deformed.scene;
    frame.reports.extend(deformed.reports);
    frame.factors.push(factor);
    Ok(())
}
