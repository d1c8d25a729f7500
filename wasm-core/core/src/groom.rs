//! The groom model: a scalp plus layers of curves under four scopes.

use crate::curves::CurveSet;
use crate::error::GroomError;
use crate::mesh::closest::ClosestPoint;
use crate::mesh::PolyMesh;

/// The four top-level hair scopes of the hair picker.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Scope {
    Head,
    Eye,
    Face,
    Body,
}

impl Scope {
    pub const ALL: [Scope; 4] = [Scope::Head, Scope::Eye, Scope::Face, Scope::Body];
    pub fn name(self) -> &'static str {
        match self {
            Scope::Head => "head",
            Scope::Eye => "eye",
            Scope::Face => "face",
            Scope::Body => "body",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|x| x.name() == s)
    }
}

/// What a layer's curves are for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    Sim,
    Style,
    Render,
}

impl Role {
    pub fn name(self) -> &'static str {
        match self {
            Role::Sim => "sim",
            Role::Style => "style",
            Role::Render => "render",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        [Role::Sim, Role::Style, Role::Render]
            .into_iter()
            .find(|x| x.name() == s)
    }
}

/// Where each curve's root sits on the scalp: a fan triangle and barycentric
/// `(u, v)` of its second and third vertex, with the projection distance.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RootBindings {
    pub triangle: Vec<u32>,
    /// `(u, v)` per root, interleaved.
    pub uv: Vec<f32>,
    /// Distance from the curve's first point to the scalp.
    pub distance: Vec<f32>,
}

/// Summary of a root binding, reported per layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BindingReport {
    pub max_distance: f64,
    pub mean_distance: f64,
}

impl RootBindings {
    /// Binds each curve's first point to the closest point of the scalp.
    pub fn bind(closest: &ClosestPoint, curves: &CurveSet) -> Self {
        let n = curves.len();
        let mut b = RootBindings {
            triangle: Vec::with_capacity(n),
            uv: Vec::with_capacity(2 * n),
            distance: Vec::with_capacity(n),
        };
        for c in 0..n {
            // A validated mesh always has a triangle, so `project` succeeds.
            if let Some(s) = closest.project(curves.root(c)) {
                b.triangle.push(s.triangle);
                b.uv.extend([s.u as f32, s.v as f32]);
                b.distance.push(s.distance as f32);
            }
        }
        b
    }

    pub fn len(&self) -> usize {
        self.triangle.len()
    }
    pub fn is_empty(&self) -> bool {
        self.triangle.is_empty()
    }

    pub fn report(&self) -> BindingReport {
        let n = self.distance.len().max(1) as f64;
        BindingReport {
            max_distance: self.distance.iter().fold(0.0f64, |m, &d| m.max(d as f64)),
            mean_distance: self.distance.iter().map(|&d| d as f64).sum::<f64>() / n,
        }
    }
}

/// One hair layer.
#[derive(Clone, Debug)]
pub struct Layer {
    pub name: String,
    pub scope: Scope,
    pub role: Role,
    pub curves: CurveSet,
    pub roots: RootBindings,
    /// Render-hair density map: one non-negative value per scalp vertex.
    pub density: Vec<f32>,
    /// Relative render-hair density of this layer (hairs per unit area, up to
    /// the global scale chosen by the requested render-hair count).
    pub render_density: f32,
    /// Display colour (linear RGB) for the viewport; the strands' root colour
    /// where the file gives colours.
    pub color: [f32; 3],
    /// The strands' tip colour where the file gives colours (USD
    /// `primvars:displayColor`); `None`: the viewport derives root and tip
    /// shades from `color`.
    pub tip_color: Option<[f32; 3]>,
}

/// A scalp plus its layers.
#[derive(Clone, Debug)]
pub struct Groom {
    pub scalp: PolyMesh,
    pub layers: Vec<Layer>,
}

impl Groom {
    /// Checks layers against the scalp: density maps sized to the scalp,
    /// finite and non-negative; root bindings for every curve.
    pub fn new(scalp: PolyMesh, layers: Vec<Layer>) -> Result<Self, GroomError> {
        for l in &layers {
            if l.density.len() != scalp.vertex_count() {
                return Err(GroomError::LengthMismatch {
                    what: "layer density map (one value per scalp vertex)",
                    expected: scalp.vertex_count(),
                    got: l.density.len(),
                });
            }
            if let Some(&d) = l.density.iter().find(|d| !(d.is_finite() && **d >= 0.0)) {
                return Err(GroomError::InvalidParameter {
                    name: "density",
                    value: d as f64,
                    expected: "a finite value >= 0 at every scalp vertex",
                });
            }
            if l.roots.len() != l.curves.len() {
                return Err(GroomError::LengthMismatch {
                    what: "root bindings (one per curve)",
                    expected: l.curves.len(),
                    got: l.roots.len(),
                });
            }
            if let Some(&t) = l
                .roots
                .triangle
                .iter()
                .find(|&&t| t as usize >= scalp.triangles().len())
            {
                return Err(GroomError::InvalidParameter {
                    name: "root triangle",
                    value: t as f64,
                    expected: "an index of a scalp triangle",
                });
            }
        }
        Ok(Self { scalp, layers })
    }

    pub fn layer(&self, index: usize) -> Result<&Layer, GroomError> {
        self.layers.get(index).ok_or(GroomError::NoSuchLayer {
            index,
            layers: self.layers.len(),
        })
    }

    /// Renames layer `index`. A name is what files call the layer: not empty
    /// (after trimming), not another layer's, at most 200 characters; USD writes
    /// it as a prim name (made valid there). Its style layer, when a file has
    /// one, follows the name when written.
    pub fn rename_layer(&mut self, index: usize, name: &str) -> Result<(), GroomError> {
        self.layer(index)?;
        self.layers[index].name = self.valid_layer_name(name, Some(index))?;
        Ok(())
    }

    /// `name` trimmed, if it can name a layer (see [`Groom::rename_layer`]);
    /// `except`: the layer being renamed, whose own name it may keep.
    pub fn valid_layer_name(
        &self,
        name: &str,
        except: Option<usize>,
    ) -> Result<String, GroomError> {
        let name = name.trim();
        let bad = |why| {
            Err(GroomError::LayerName {
                name: name.to_string(),
                why,
            })
        };
        if name.is_empty() {
            return bad("a layer needs a name");
        }
        if name.chars().count() > 200 {
            return bad("longer than 200 characters");
        }
        if name.chars().any(char::is_control) {
            return bad("holds control characters");
        }
        if self
            .layers
            .iter()
            .enumerate()
            .any(|(i, l)| Some(i) != except && l.name == name)
        {
            return bad("another layer has it");
        }
        Ok(name.to_string())
    }

    /// Puts layer `index` under `scope` (imported layers land in `head`).
    pub fn set_layer_scope(&mut self, index: usize, scope: Scope) -> Result<(), GroomError> {
        self.layer(index)?;
        self.layers[index].scope = scope;
        Ok(())
    }

    pub fn sim_guide_count(&self) -> usize {
        self.layers
            .iter()
            .filter(|l| l.role == Role::Sim)
            .map(|l| l.curves.len())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scope_and_role_names_round_trip() {
        for s in Scope::ALL {
            assert_eq!(Scope::parse(s.name()), Some(s));
        }
        for r in [Role::Sim, Role::Style, Role::Render] {
            assert_eq!(Role::parse(r.name()), Some(r));
        }
        assert_eq!(Scope::parse("tail"), None);
    }
}

#[cfg(test)]
mod layer_meta_tests {
    #[test]
    fn layers_are_renamed_and_rescoped_with_named_errors() {
        let mut g = crate::demo::small(0.02);
        g.rename_layer(0, "  fringe ").unwrap();
        assert_eq!(g.layers[0].name, "fringe");
        let other = g.layers[1].name.clone();
        let e = g.rename_layer(0, &other).unwrap_err().to_string();
        assert!(e.contains("another layer has it"), "{e}");
        assert!(g
            .rename_layer(0, "   ")
            .unwrap_err()
            .to_string()
            .contains("needs a name"));
        assert!(g.rename_layer(99, "x").is_err());
        assert_eq!(g.layers[0].name, "fringe", "a refused name changes nothing");
        g.set_layer_scope(0, super::Scope::Face).unwrap();
        assert_eq!(g.layers[0].scope, super::Scope::Face);
        assert!(g.set_layer_scope(99, super::Scope::Eye).is_err());
    }
}
