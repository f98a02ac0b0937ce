//! Deforming several strokes together: one common pivot, each stroke keeping its own area, the
//! markings of every deformed stroke following it.

use kurbo::Point;

use super::area::AreaMeasure;
use super::constraints::SceneConstraints;
use super::markings::MarkingBinding;
use super::restore::{restore_area, DeformOptions, StrokeReport};
use super::squash::{control_point_centre, squash_shape, Squash};
use super::DeformError;
use crate::scene::{Scene, Stroke};

/// Which strokes a deformation acts on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Selection {
    /// Every stroke that is not a marking (markings follow their parents).
    All,
    /// These strokes, by id. A listed marking whose parent (or an ancestor) is deformed too
    /// follows it instead of being solved on its own.
    Strokes(Vec<String>),
}

/// A marking that follows its parent.
#[derive(Clone, Debug, PartialEq)]
struct Follower {
    marking: usize,
    parent: usize,
    binding: MarkingBinding,
}

/// A prepared deformation of a scene: the strokes to solve, their constraints, the common
/// pivot and the markings bound to their parents. Binding happens once, here; every
/// [`DeformPlan::apply`] starts again from the scene as it was, so an editor's slider or an
/// animation can call it for many factors.
#[derive(Clone, Debug, PartialEq)]
pub struct DeformPlan {
    original: Scene,
    /// Indices into `original.strokes` of the strokes whose area is restored.
    solved: Vec<usize>,
    constraints: SceneConstraints,
    /// In an order where every parent comes before its markings.
    followers: Vec<Follower>,
    pivot: Point,
    /// Each solved stroke's area before the deformation, by the first measure asked: every
    /// [`DeformPlan::apply`] needs it, and for a folded stroke it is a boolean union.
    targets: Targets,
}

/// The cached target areas of [`DeformPlan`], one per solved stroke: a cache, so it takes no
/// part in comparing plans.
#[derive(Clone, Debug, Default)]
struct Targets(Vec<std::sync::OnceLock<(AreaMeasure, f64)>>);

impl PartialEq for Targets {
    fn eq(&self, _: &Targets) -> bool {
        true
    }
}

impl Targets {
    /// The area of `stroke` (the `k`-th solved stroke) by `measure`, from the cache when it
    /// was measured the same way before.
    fn get(&self, k: usize, stroke: &Stroke, measure: &AreaMeasure) -> f64 {
        match self.0.get(k).and_then(|slot| slot.get()) {
            Some((cached, area)) if cached == measure => *area,
            _ => {
                let area = measure.measure(stroke);
                if let Some(slot) = self.0.get(k) {
                    // Only the first measure is kept; another one is measured each time.
                    let _ = slot.set((*measure, area));
                }
                area
            }
        }
    }
}

/// A deformed scene and one report per solved stroke, in scene order.
#[derive(Clone, Debug, PartialEq)]
pub struct Deformed {
    pub scene: Scene,
    pub reports: Vec<StrokeReport>,
}

impl DeformPlan {
    /// Checks the selection and constraints against `scene`, binds the markings that will
    /// follow and computes the default pivot (the centre of the bounding box of the solved
    /// strokes' control points).
    pub fn new(
        scene: &Scene,
        selection: &Selection,
        constraints: &SceneConstraints,
    ) -> Result<DeformPlan, DeformError> {
        scene
            .validate()
            .map_err(|errors| DeformError::InvalidScene {
                message: errors.to_string(),
            })?;
        constraints.check(scene)?;
        let index_of = |id: &str| {
            scene
                .strokes
                .iter()
                .position(|stroke| stroke.id == id)
                .ok_or_else(|| DeformError::UnknownStroke { id: id.to_owned() })
        };
        let parent_index = scene.parent_indices();
        let mut selected = vec![false; scene.strokes.len()];
        match selection {
            Selection::All => {
                for (index, parent) in parent_index.iter().enumerate() {
                    selected[index] = parent.is_none();
                }
            }
            Selection::Strokes(ids) => {
                for id in ids {
                    selected[index_of(id)?] = true;
                }
            }
        }
        // A stroke follows when its parent is solved or follows; validation guarantees the
        // parent chains end, so sorting by depth (parents above a stroke) puts parents first.
        let depth = depths(&parent_index);
        let mut order: Vec<usize> = (0..scene.strokes.len()).collect();
        order.sort_by_key(|&index| depth[index]);
        let mut moves = vec![false; scene.strokes.len()];
        let mut solved = Vec::new();
        let mut followers = Vec::new();
        for &index in &order {
            match parent_index[index] {
                Some(parent) if moves[parent] => {
                    let binding =
                        MarkingBinding::bind(&scene.strokes[index], &scene.strokes[parent]);
                    followers.push(Follower {
                        marking: index,
                        parent,
                        binding,
                    });
                    moves[index] = true;
                }
                _ if selected[index] => {
                    solved.push(index);
                    moves[index] = true;
                }
                _ => {}
            }
        }
        if solved.is_empty() {
            return Err(DeformError::EmptySelection);
        }
        solved.sort_unstable();
        for id in constraints.strokes.keys() {
            let index = index_of(id)?;
            if !solved.contains(&index) && !constraints.get(id).is_empty() {
                return Err(DeformError::ConstraintOnUnsolvedStroke { stroke: id.clone() });
            }
        }
        let pivot = control_point_centre(solved.iter().map(|&index| &scene.strokes[index]))
            .ok_or(DeformError::EmptySelection)?;
        Ok(DeformPlan {
            original: scene.clone(),
            targets: Targets(vec![std::sync::OnceLock::new(); solved.len()]),
            solved,
            constraints: constraints.clone(),
            followers,
            pivot,
        })
    }

    /// The scene the plan deforms.
    pub fn scene(&self) -> &Scene {
        &self.original
    }

    /// The ids of the strokes whose area is restored, in scene order.
    pub fn solved_ids(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        self.solved
            .iter()
            .map(|&index| self.original.strokes[index].id.as_str())
    }

    /// The ids of the markings that follow a deformed parent, parents first.
    pub fn follower_ids(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        self.followers
            .iter()
            .map(|follower| self.original.strokes[follower.marking].id.as_str())
    }

    /// The pivot used when the squash gives none.
    pub fn default_pivot(&self) -> Point {
        self.pivot
    }

    /// Squashes and restores the `k`-th solved stroke (in [`DeformPlan::solved_ids`] order),
    /// starting from the original scene and writing it into `scene` (a copy of the plan's
    /// scene being built). On error `scene` is unchanged.
    pub fn deform_stroke(
        &self,
        scene: &mut Scene,
        k: usize,
        squash: &Squash,
        options: &DeformOptions,
    ) -> Result<StrokeReport, DeformError> {
        let direction = squash.check()?;
        let &index = self.solved.get(k).ok_or(DeformError::InvalidParameter {
            name: "solved stroke number",
            value: k as f64,
            expected: "below the number of solved strokes",
        })?;
        let original = &self.original.strokes[index];
        let constraints = self.constraints.get(&original.id);
        let target = self.targets.get(k, original, &options.area);
        let mut stroke = original.clone();
        let pivot = squash.pivot.unwrap_or(self.pivot);
        squash_shape(&mut stroke, pivot, direction, squash, &constraints)?;
        let report = restore_area(&mut stroke, target, &constraints, options)?;
        if let Some(slot) = scene.strokes.get_mut(index) {
            *slot = stroke;
        }
        Ok(report)
    }

    /// Moves every following marking to its parent as the parent is in `scene` now. On error
    /// `scene` is unchanged.
    pub fn follow_markings(&self, scene: &mut Scene) -> Result<(), DeformError> {
        let mut updated = scene.strokes.clone();
        for follower in &self.followers {
            let original = &self.original.strokes[follower.marking];
            let parent = updated[follower.parent].clone();
            follower
                .binding
                .apply(original, &parent, &mut updated[follower.marking])?;
        }
        scene.strokes = updated;
        Ok(())
    }

    /// Squashes every solved stroke, restores each one's area and moves the markings.
    pub fn apply(&self, squash: &Squash, options: &DeformOptions) -> Result<Deformed, DeformError> {
        options.check()?;
        let mut scene = self.original.clone();
        let mut reports = Vec::with_capacity(self.solved.len());
        for k in 0..self.solved.len() {
            reports.push(self.deform_stroke(&mut scene, k, squash, options)?);
        }
        self.follow_markings(&mut scene)?;
        Ok(Deformed { scene, reports })
    }
}

/// Squashes or stretches the selected strokes of `scene` about one common pivot, each keeping
/// its own area, with markings following. The input scene is never changed.
pub fn deform_scene(
    scene: &Scene,
    selection: &Selection,
    constraints: &SceneConstraints,
    squash: &Squash,
    options: &DeformOptions,
) -> Result<Deformed, DeformError> {
    DeformPlan::new(scene, selection, constraints)?.apply(squash, options)
}
/// How many parents above each stroke, for acyclic `parent_index` (validation guarantees it):
/// each chain is walked once and its depths filled in on the way back, so that a chain of n
/// markings costs n steps, not n² / 2.
fn depths(parent_index: &[Option<usize>]) -> Vec<usize> {
    let mut depth: Vec<Option<usize>> = vec![None; parent_index.len()];
    let mut walk = Vec::new();
    for start in 0..parent_index.len() {
        let mut current = Some(start);
        // Up to the first stroke whose depth is known, or the top of the chain.
        let mut base = 0;
        while let Some(index) = current {
            if let Some(known) = depth[index] {
                base = known + 1;
                break;
            }
            if walk.len() > parent_index.len() {
                break; // a cycle, which validation rules out; never loop on it
            }
            walk.push(index);
            current = parent_index[index];
        }
        for index in walk.drain(..).rev() {
            depth[index] = Some(base);
            base += 1;
        }
    }
    depth.into_iter().map(|d| d.unwrap_or(0)).collect()
}

#[cfg(test)]
mod depth_tests {
    use super::depths;

    #[test]
    fn depths_count_the_parents_above_in_any_order() {
        // 3 -> 1 -> 0 (3's parent is 1, 1's is 0), 2 alone, 4 -> 3.
        let parents = [None, Some(0), None, Some(1), Some(3)];
        assert_eq!(depths(&parents), [0, 1, 0, 2, 3]);
        // A long chain, each stroke the parent of the one before it.
        let n = 10_000;
        let chain: Vec<Option<usize>> = (0..n).map(|i| (i + 1 < n).then_some(i + 1)).collect();
        let depth = depths(&chain);
        assert_eq!(depth[0], n - 1);
        assert_eq!(depth[n - 1], 0);
    }
}
