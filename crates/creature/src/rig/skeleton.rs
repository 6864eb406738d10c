//! The skeleton as arrays (names, parents, rest transforms), ozz-animation style: joints are
//! stored depth-first, so a parent's index is always lower than its children's and local to
//! model space is one forward loop.

use glam::{Affine3A, Quat, Vec3};

/// A rigid transform: rotation, then translation. (Scale is baked into the geometry.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation, in the parent's frame.
    pub translation: Vec3,
    /// Rotation, in the parent's frame.
    pub rotation: Quat,
}

impl Transform {
    /// No translation, no rotation.
    pub const IDENTITY: Transform = Transform { translation: Vec3::ZERO, rotation: Quat::IDENTITY };

    /// A pure translation.
    #[must_use]
    pub fn from_translation(translation: Vec3) -> Transform {
        Transform { translation, rotation: Quat::IDENTITY }
    }

    /// As an affine matrix.
    #[must_use]
    pub fn to_affine(self) -> Affine3A {
        Affine3A::from_rotation_translation(self.rotation, self.translation)
    }
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

/// A joint hierarchy with its rest pose.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Skeleton {
    /// Joint names (letters, digits and `_` only).
    pub names: Vec<String>,
    /// Parent of each joint; `None` for the root. Always lower than the joint's own index.
    pub parents: Vec<Option<usize>>,
    /// Rest pose, each joint relative to its parent.
    pub rest: Vec<Transform>,
}

impl Skeleton {
    /// Number of joints.
    #[must_use]
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether there are no joints.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Appends a joint and returns its index.
    ///
    /// # Panics
    /// If `parent` is not an existing joint.
    pub fn push(&mut self, name: impl Into<String>, parent: Option<usize>, rest: Transform) -> usize {
        if let Some(p) = parent {
            assert!(p < self.len(), "parent {p} of a new joint does not exist");
        }
        self.names.push(name.into());
        self.parents.push(parent);
        self.rest.push(rest);
        self.len() - 1
    }

    /// Appends a joint at model-space position `at`, with no rotation in model space, under
    /// `parent`, keeping `model` (the model-space rest transforms so far) in step.
    ///
    /// # Panics
    /// If `parent` is not an existing joint or `model` is not as long as the skeleton.
    pub fn push_at(&mut self, model: &mut Vec<Affine3A>, name: impl Into<String>, parent: usize, at: Vec3) -> usize {
        assert_eq!(model.len(), self.len(), "model transforms out of step with the skeleton");
        let inv = model[parent].inverse();
        let (_, rot, _) = inv.to_scale_rotation_translation();
        let local = Transform { translation: inv.transform_point3(at), rotation: rot.normalize() };
        let j = self.push(name, Some(parent), local);
        model.push(Affine3A::from_translation(at));
        j
    }

    /// Index of the joint named `name`.
    #[must_use]
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Model-space transforms from local ones, in one forward loop.
    ///
    /// # Panics
    /// If `local` or `out` is not as long as the skeleton.
    pub fn model_from_local(&self, local: &[Transform], out: &mut [Affine3A]) {
        assert!(local.len() == self.len() && out.len() == self.len(), "pose length differs from the skeleton's");
        for i in 0..self.len() {
            let l = local[i].to_affine();
            out[i] = match self.parents[i] {
                Some(p) => out[p] * l,
                None => l,
            };
        }
    }

    /// The rest pose in model space.
    #[must_use]
    pub fn rest_model(&self) -> Vec<Affine3A> {
        let mut out = vec![Affine3A::IDENTITY; self.len()];
        self.model_from_local(&self.rest, &mut out);
        out
    }
}

/// A number in decimal, at least `width` digits (zeros in front), as `format!("{k:0width$}")`
/// writes it, without the formatter: joint names are made for every limb the build tries.
pub(crate) struct Digits {
    buf: [u8; 20],
    start: usize,
}

impl Digits {
    /// `k` in at least `width` digits (at most 20).
    pub(crate) fn new(mut k: usize, width: usize) -> Digits {
        let mut buf = [b'0'; 20];
        let mut start = buf.len();
        while k > 0 || start == buf.len() {
            start -= 1;
            buf[start] = b'0' + (k % 10) as u8;
            k /= 10;
        }
        Digits { buf, start: start.min(buf.len() - width.min(buf.len())) }
    }

    /// The digits.
    pub(crate) fn as_str(&self) -> &str {
        std::str::from_utf8(&self.buf[self.start..]).unwrap_or_default()
    }
}

/// The pieces joined in order, in a string made once at its length.
pub(crate) fn joined(pieces: &[&str]) -> String {
    let mut s = String::with_capacity(pieces.iter().map(|p| p.len()).sum());
    for p in pieces {
        s.push_str(p);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digits_and_names_are_the_formatter_s() {
        for k in [0, 1, 7, 9, 10, 42, 99, 100, 101, 999, 12_345, usize::MAX] {
            assert_eq!(Digits::new(k, 2).as_str(), format!("{k:02}"));
            assert_eq!(Digits::new(k, 1).as_str(), format!("{k}"));
            assert_eq!(Digits::new(k, 0).as_str(), format!("{k}"));
        }
        assert_eq!(joined(&["leg", "1", "_upper_", "L"]), "leg1_upper_L");
        assert_eq!(joined(&[]), "");
    }

    #[test]
    fn forward_loop_composes_parents() {
        let mut s = Skeleton::default();
        let r = s.push("root", None, Transform::from_translation(Vec3::Y));
        let a = s.push(
            "a",
            Some(r),
            Transform { translation: Vec3::Z, rotation: Quat::from_rotation_x(std::f32::consts::FRAC_PI_2) },
        );
        s.push("b", Some(a), Transform::from_translation(Vec3::Z));
        let m = s.rest_model();
        assert!((m[2].translation - glam::Vec3A::new(0.0, 0.0, 1.0)).length() < 1e-6);
        assert_eq!(s.find("b"), Some(2));
        assert_eq!(s.find("c"), None);
    }
}
