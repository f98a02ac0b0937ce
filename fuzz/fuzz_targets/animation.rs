//! The animation evaluator on accepted scenes with generated animations (property tracks on
//! points and pointed caps, deformation tracks exact and annealed, every easing): never a
//! panic; the animated scene writes and reads back equal; a frame that can be computed is a
//! valid scene without an animation, whose geometry holds, and computing it again gives the
//! same scene.
#![no_main]

use arbitrary::{Arbitrary, Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use xbsc::animation::{
    scene_at, Animation, CapEnd, DeformTrack, Easing, Key, PointField, Property, PropertyKeys,
    PropertyTrack, Timeline, Track, SEED_LIMIT,
};
use xbsc::deform::{AnnealOptions, Axis, Method, SquashMode};
use xbsc::{Cap, Color, Scene};
use xbsc_fuzz::{check_geometry, FuzzScene};

fn easing(u: &mut Unstructured) -> Result<Easing> {
    Ok(match u.int_in_range(0u8..=7)? {
        0 => Easing::Linear,
        1 => Easing::Hold,
        2 => Easing::Ease,
        3 => Easing::EaseIn,
        4 => Easing::EaseOut,
        5 => Easing::EaseInOut,
        _ => {
            let [x1, x2]: [u8; 2] = u.arbitrary()?;
            let [y1, y2]: [i16; 2] = u.arbitrary()?;
            // x in 0..=1, y within ±100 (the format's bounds), often beyond 0..1.
            Easing::CubicBezier([
                f64::from(x1) / 255.0,
                f64::from(y1) / 327.67,
                f64::from(x2) / 255.0,
                f64::from(y2) / 327.67,
            ])
        }
    })
}

/// 1 to 4 keys at increasing times within `duration`, values from `value`.
fn keys<T>(
    u: &mut Unstructured,
    duration: f64,
    mut value: impl FnMut(&mut Unstructured) -> Result<T>,
) -> Result<Vec<Key<T>>> {
    let count = u.int_in_range(1usize..=4)?;
    let mut times: Vec<f64> = (0..count)
        .map(|_| Ok(f64::from(u.int_in_range(0u16..=1000)?) / 1000.0 * duration))
        .collect::<Result<_>>()?;
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
        .into_iter()
        .map(|time| {
            Ok(Key {
                time,
                value: value(u)?,
                easing: easing(u)?,
            })
        })
        .collect()
}

fn property_track(u: &mut Unstructured, scene: &Scene, duration: f64) -> Result<PropertyTrack> {
    let stroke = &scene.strokes[u.choose_index(scene.strokes.len())?];
    let pointed = |cap: &Cap| matches!(cap, Cap::Point { .. });
    let ends: Vec<CapEnd> = [
        (CapEnd::Start, &stroke.caps.start),
        (CapEnd::End, &stroke.caps.end),
    ]
    .into_iter()
    .filter(|(_, cap)| pointed(cap))
    .map(|(end, _)| end)
    .collect();
    if !ends.is_empty() && u.ratio(1u8, 6)? {
        let end = ends[u.choose_index(ends.len())?];
        return Ok(PropertyTrack {
            stroke: stroke.id.clone(),
            property: Property::CapLength(end),
            keys: PropertyKeys::Number(keys(u, duration, |u| {
                Ok(f64::from(u.int_in_range(1u16..=2000)?) / 100.0)
            })?),
        });
    }
    let index = u.choose_index(stroke.points.len())?;
    let field = PointField::ALL[u.choose_index(PointField::ALL.len())?].1;
    let keys = match field {
        PointField::Color1 | PointField::Color2 => PropertyKeys::Color(keys(u, duration, |u| {
            let [r, g, b, a]: [u8; 4] = u.arbitrary()?;
            Ok(Color::rgba(r, g, b, a))
        })?),
        PointField::X | PointField::Y => PropertyKeys::Number(keys(u, duration, |u| {
            Ok(f64::from(u.int_in_range(-200i16..=600)?))
        })?),
        PointField::R1 | PointField::R2 => PropertyKeys::Number(keys(u, duration, |u| {
            Ok(f64::from(u.int_in_range(0u16..=200)?) / 2.0)
        })?),
    };
    Ok(PropertyTrack {
        stroke: stroke.id.clone(),
        property: Property::Point { index, field },
        keys,
    })
}

fn deform_track(u: &mut Unstructured, scene: &Scene, duration: f64) -> Result<DeformTrack> {
    let mut strokes: Vec<String> = scene
        .strokes
        .iter()
        .filter(|_| u.ratio(1u8, 2).unwrap_or(false))
        .map(|s| s.id.clone())
        .collect();
    if strokes.is_empty() {
        strokes.push(scene.strokes[0].id.clone());
    }
    let mut track = DeformTrack::new(
        strokes,
        keys(u, duration, |u| {
            Ok(f64::from(u.int_in_range(5u16..=400)?) / 100.0)
        })?,
    );
    track.axis = match u.int_in_range(0u8..=2)? {
        0 => Axis::X,
        1 => Axis::Y,
        _ => Axis::Degrees(f64::from(u.int_in_range(-360i16..=360)?)),
    };
    if u.ratio(1u8, 3)? {
        track.mode = SquashMode::Skeleton;
    }
    if u.ratio(1u8, 4)? {
        track.method = Method::Anneal(
            AnnealOptions::default()
                .with_iterations(1 + usize::from(u.int_in_range(0u8..=20)?))
                // Below 2^53, the seeds a file holds (a larger one is refused by validate).
                .with_seed(u.arbitrary::<u64>()? % SEED_LIMIT),
        );
    }
    Ok(track)
}

#[derive(Debug)]
struct Input {
    scene: Scene,
    times: Vec<f64>,
}

impl<'a> Arbitrary<'a> for Input {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let mut scene = FuzzScene::arbitrary(u)?.0;
        let fps = f64::from(u.int_in_range(1u8..=30)?);
        let frames = u.int_in_range(1u16..=60)?;
        let duration = f64::from(frames) / fps;
        let count = u.int_in_range(0usize..=4)?;
        let mut tracks = Vec::with_capacity(count);
        for _ in 0..count {
            tracks.push(if u.arbitrary()? {
                Track::Property(property_track(u, &scene, duration)?)
            } else {
                Track::Deform(deform_track(u, &scene, duration)?)
            });
        }
        scene.animation = Some(Animation {
            fps,
            duration,
            looping: u.arbitrary()?,
            tracks,
        });
        if let Err(errors) = scene.validate() {
            panic!("the generator made an invalid animation:\n{errors}\n{scene:?}");
        }
        let times = (0..3)
            .map(|_| Ok(f64::from(u.int_in_range(0u16..=1200)?) / 1000.0 * duration))
            .collect::<Result<_>>()?;
        Ok(Input { scene, times })
    }
}

fuzz_target!(|input: Input| {
    let scene = &input.scene;
    let written = scene.to_json_string();
    let read = Scene::from_json_str(&written).expect("the writer's animation reads back");
    assert_eq!(&read, scene, "{written}");
    let timeline = Timeline::of(scene.animation.as_ref().unwrap());
    let first_frames = timeline.times().take(2);
    for t in input.times.iter().copied().chain(first_frames) {
        if let Ok(frame) = scene_at(scene, t) {
            assert!(frame.scene.animation.is_none());
            assert!(frame.scene.validate().is_ok(), "at {t}: {:?}", frame.scene);
            check_geometry(&frame.scene);
            let again = scene_at(scene, t).expect("the same time succeeds again");
            assert_eq!(again, frame, "at {t}");
        }
    }
});
