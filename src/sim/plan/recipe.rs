//! Recipes: an operator described as data before it is built (thesis 1.4, 3.11, 3.12, 3.16-3.18,
//! 3.21). A rule of the planner proposes a [`Recipe`]; only the chosen one is built, by
//! [`Recipe::build`] from the occluder. A recipe knows the shape, the cost of one product and
//! the name of the operator it builds (tested against the built operator for every rule), so a
//! plan can be explained without building anything.

use crate::sim::builders::{conv_window_2d, halfway_1d, point_sampled, point_sampled_2d, rank_one, tensor_entry};
use crate::sim::occluder::Occluder;
use crate::sim::operator::{check_dense, costs, kind, Circulant2D, ConvOutput, Cost, Operator, Separable, Toeplitz};
use crate::sim::scene::SceneError;
use nalgebra::DMatrix;
use serde::Serialize;

/// One scene plane of a depth stack.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StackPlane {
    /// Occluder height over this plane's distance (0.5 is halfway).
    pub fraction: f64,
    /// The plane's distance when its near-field falloff exceeds the tolerance.
    pub falloff_distance: Option<f64>,
    /// Halfway and paraxial: the structured halfway operator; otherwise dense point sampling.
    pub fast: bool,
}

/// One more occluding layer of a non-planar occluder.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerCells {
    /// Height above the observation plane.
    pub height: f64,
    /// Its cells evenly across the field of view.
    #[serde(skip)]
    pub cells: Vec<f64>,
    /// How many cells.
    pub count: usize,
}

/// An operator described by the data it is built from (`n` is the nominal resolution; `ns`,
/// `no` the scene and observation pixels per side of a stretched operator, `ns + no = 2n`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "recipe", rename_all = "kebab-case")]
pub enum Recipe {
    /// Flat glass frames by Snell's law, dense `n x n` (3.21).
    Glass {
        /// Resolution.
        n: usize,
        /// Scene distance.
        distance: f64,
        /// Glass thickness.
        thickness: f64,
        /// Refractive index.
        index: f64,
    },
    /// A non-planar occluder: dense point-sampled blocks, one per scene plane, each ray's
    /// transmission the product over the layers it crosses (3.16).
    Layered {
        /// Resolution.
        n: usize,
        /// Height of the planar occluder (`depth * distance`).
        mask_height: f64,
        /// The extra layers.
        layers: Vec<LayerCells>,
        /// Scene-plane distances.
        distances: Vec<f64>,
    },
    /// Several scene planes: a sum of one operator per plane (3.16).
    DepthStack {
        /// Resolution.
        n: usize,
        /// 2D planes of `n x n` pixels.
        two_d: bool,
        /// Whether the mask repeats (a fast 1D plane is then circulant, else Toeplitz).
        repeat: bool,
        /// The planes.
        planes: Vec<StackPlane>,
    },
    /// Point-sampled square operator at `depth`, with near-field falloff at `falloff_distance`
    /// when given (3.12), dense `n x n`.
    PointSampled {
        /// Resolution.
        n: usize,
        /// Occluder depth.
        depth: f64,
        /// Distance for the falloff.
        falloff_distance: Option<f64>,
    },
    /// The stretched rectangular Toeplitz operator off halfway (3.11), `no x ns`.
    StretchedToeplitz {
        /// Scene pixels.
        ns: usize,
        /// Observation pixels.
        no: usize,
    },
    /// A repeating mask halfway: circulant (3.6).
    Circulant {
        /// Resolution.
        n: usize,
    },
    /// A finite mask halfway: square Toeplitz (3.11).
    HalfwayToeplitz {
        /// Resolution.
        n: usize,
    },
    /// The dense 2D point-sampled operator with falloff (3.12), `n^2 x n^2`.
    #[serde(rename = "point-sampled-2d")]
    PointSampled2D {
        /// Resolution.
        n: usize,
        /// Occluder depth.
        depth: f64,
        /// Distance for the falloff.
        falloff_distance: Option<f64>,
    },
    /// The `no x no` window of the linear 2D convolution of an `ns x ns` scene (3.11 along both
    /// axes; halfway `ns = no = n`, 3.17).
    #[serde(rename = "conv-window-2d")]
    ConvWindow2D {
        /// Scene pixels per side.
        ns: usize,
        /// Observation pixels per side.
        no: usize,
    },
    /// A rank-1 2D mask halfway: `U X V^T` of two flatland operators (3.18).
    Separable {
        /// Resolution.
        n: usize,
        /// Whether the mask repeats (circulant factors) or not (Toeplitz factors).
        repeat: bool,
    },
    /// A repeating 2D mask halfway: 2D circulant (3.17).
    #[serde(rename = "circulant-2d")]
    Circulant2D {
        /// Resolution.
        n: usize,
    },
    /// Any 2D mask halfway as a dense `n^2 x n^2` tensor (3.17).
    #[serde(rename = "dense-tensor-2d")]
    DenseTensor2D {
        /// Resolution.
        n: usize,
        /// Whether the mask repeats.
        repeat: bool,
    },
}

/// The cost of the halfway flatland operator of a mask of resolution `n`.
fn halfway_cost(n: usize, repeat: bool) -> Cost {
    if repeat {
        costs::circulant(n)
    } else {
        costs::toeplitz(n, n)
    }
}

impl Recipe {
    /// `(rows, cols)` of the operator: observation and scene values (all planes).
    pub fn shape(&self) -> (usize, usize) {
        match self {
            Self::Glass { n, .. }
            | Self::PointSampled { n, .. }
            | Self::Circulant { n }
            | Self::HalfwayToeplitz { n } => (*n, *n),
            Self::Layered { n, distances, .. } => (*n, n * distances.len()),
            Self::DepthStack { n, two_d, planes, .. } => {
                let m = if *two_d { n * n } else { *n };
                (m, m * planes.len())
            }
            Self::StretchedToeplitz { ns, no } => (*no, *ns),
            Self::ConvWindow2D { ns, no } => (no * no, ns * ns),
            Self::PointSampled2D { n, .. }
            | Self::Separable { n, .. }
            | Self::Circulant2D { n }
            | Self::DenseTensor2D { n, .. } => (n * n, n * n),
        }
    }

    /// Scene and observation pixels per plane (per side in 2D).
    pub fn pixels(&self) -> (usize, usize) {
        match self {
            Self::StretchedToeplitz { ns, no } | Self::ConvWindow2D { ns, no } => (*ns, *no),
            Self::Glass { n, .. }
            | Self::Layered { n, .. }
            | Self::DepthStack { n, .. }
            | Self::PointSampled { n, .. }
            | Self::Circulant { n }
            | Self::HalfwayToeplitz { n }
            | Self::PointSampled2D { n, .. }
            | Self::Separable { n, .. }
            | Self::Circulant2D { n }
            | Self::DenseTensor2D { n, .. } => (*n, *n),
        }
    }

    /// The name of the operator it builds ([`Operator::kind`]).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Glass { .. }
            | Self::PointSampled { .. }
            | Self::PointSampled2D { .. }
            | Self::DenseTensor2D { .. } => kind::DENSE,
            Self::Layered { .. } | Self::DepthStack { .. } => kind::STACK,
            Self::StretchedToeplitz { .. } | Self::HalfwayToeplitz { .. } => kind::TOEPLITZ,
            Self::Circulant { .. } => kind::CIRCULANT,
            Self::ConvWindow2D { .. } => kind::CONV_2D_WINDOW,
            Self::Separable { .. } => kind::SEPARABLE,
            Self::Circulant2D { .. } => kind::CIRCULANT_2D,
        }
    }

    /// The cost of one product of the operator it builds ([`Operator::cost`], from the shape
    /// alone).
    pub fn product_cost(&self) -> Cost {
        match self {
            Self::Glass { n, .. } | Self::PointSampled { n, .. } => costs::dense(*n, *n),
            Self::PointSampled2D { n, .. } | Self::DenseTensor2D { n, .. } => costs::dense(n * n, n * n),
            Self::Layered { n, distances, .. } => costs::stack(distances.iter().map(|_| costs::dense(*n, *n))),
            Self::DepthStack {
                n,
                two_d,
                repeat,
                planes,
            } => costs::stack(planes.iter().map(|p| match (p.fast, *two_d) {
                (true, false) => halfway_cost(*n, *repeat),
                (true, true) => Self::ConvWindow2D { ns: *n, no: *n }.product_cost(),
                (false, false) => costs::dense(*n, *n),
                (false, true) => costs::dense(n * n, n * n),
            })),
            Self::StretchedToeplitz { ns, no } => costs::toeplitz(*no, *ns),
            Self::Circulant { n } => costs::circulant(*n),
            Self::HalfwayToeplitz { n } => costs::toeplitz(*n, *n),
            Self::ConvWindow2D { ns, no } => {
                let l = ns + no - 1;
                costs::conv_2d(
                    (*ns, *ns),
                    (l, l),
                    ConvOutput::Window {
                        row: ns - 1,
                        col: ns - 1,
                        rows: *no,
                        cols: *no,
                    },
                )
            }
            Self::Separable { n, repeat } => {
                let one = halfway_cost(*n, *repeat);
                costs::separable(one, one, *n, *n)
            }
            Self::Circulant2D { n } => costs::circulant_2d(*n, *n),
        }
    }

    /// Why this representation is exact here (what `--explain` prints beside the operator).
    pub fn why(&self) -> String {
        match self {
            Self::Glass { .. } => "dense: refraction moves light by non-integer pixel offsets (shared linearly), with near-field falloff (3.21)".into(),
            Self::Layered { .. } => "a sum over scene planes of dense point-sampled blocks, each ray's transmission the product over the layers it crosses (3.16)".into(),
            Self::DepthStack { two_d, planes, .. } => format!(
                "a sum over {} scene planes{}, each point-sampled (an exact structured form only for a plane with the occluder halfway)",
                planes.len(),
                if *two_d { " of n x n pixels" } else { "" }
            ),
            Self::PointSampled { falloff_distance: Some(_), .. } => "dense: the near-field falloff multiplies the occlusion matrix elementwise (3.12), which breaks Toeplitz structure".into(),
            Self::PointSampled { falloff_distance: None, .. } => "dense: point-sampled square operator off halfway (geometry.off_halfway = \"point-sampled\")".into(),
            Self::StretchedToeplitz { ns, no } => format!(
                "stretched rectangular Toeplitz (3.11): {no} observation x {ns} scene pixels, exact and binary; depth rounded to {ns}/{} = {:.6}",
                ns + no,
                *ns as f64 / (ns + no) as f64
            ),
            Self::Circulant { .. } => "circulant: a repeating mask halfway under the paraxial approximation is diagonalised by the FFT".into(),
            Self::HalfwayToeplitz { .. } => "Toeplitz: a non-repeating mask halfway; products by FFT embedding".into(),
            Self::PointSampled2D { n, .. } => format!(
                "dense 2D point-sampled operator: the near-field falloff (D^2/(D^2 + r^2))^2 depends on the offset s - x while the mask is read at (1 - f) x + f s, so no convolution represents their product ({} x {} entries)",
                n * n,
                n * n
            ),
            Self::ConvWindow2D { ns, no } if ns == no => "2D linear convolution: a 2D mask halfway is the central n x n window of the full convolution, by padded 2D FFT (no dense matrix)".into(),
            Self::ConvWindow2D { ns, no } => format!(
                "stretched 2D convolution (3.11 along both axes): {no} x {no} observation of a {ns} x {ns} scene, a window of the linear convolution by padded 2D FFT; depth rounded to {ns}/{} = {:.6}",
                ns + no,
                *ns as f64 / (ns + no) as f64
            ),
            Self::Separable { repeat, .. } => format!(
                "separable: two {} flatland operators, O(n^2 log n) per product",
                if *repeat { "circulant" } else { "Toeplitz" }
            ),
            Self::Circulant2D { .. } => "2D circulant: diagonalised by the 2D FFT".into(),
            Self::DenseTensor2D { .. } => "dense: the 2D tensor operator".into(),
        }
    }

    /// Build the operator from the occluder the recipe was planned for.
    pub fn build(&self, occ: &Occluder) -> Result<Operator, SceneError> {
        Ok(match self {
            Self::Glass {
                n,
                distance,
                thickness,
                index,
            } => {
                check_dense(*n, *n)?;
                let frame: Vec<bool> = occ.cells().iter().map(|&c| c > 0.5).collect();
                Operator::Dense(crate::sim::glass::glass_operator(
                    &frame, *n, 1.0, *distance, *thickness, *index,
                ))
            }
            Self::Layered {
                n,
                mask_height,
                layers,
                distances,
            } => {
                use crate::sim::layers::{layered_operator, Grid, Layer};
                let mut all = vec![Layer {
                    height: *mask_height,
                    cells: occ.cells().to_vec(),
                    grid: Grid::Mask {
                        n: *n,
                        repeat: occ.repeat(),
                    },
                }];
                all.extend(layers.iter().map(|l| Layer {
                    height: l.height,
                    cells: l.cells.clone(),
                    grid: Grid::Even,
                }));
                layered_operator(&all, distances, *n)?
            }
            Self::DepthStack { n, two_d, planes, .. } => {
                let mut ops = vec![];
                for p in planes {
                    ops.push(match (p.fast, *two_d) {
                        (true, false) => halfway_1d(occ),
                        (true, true) => conv_window_2d(occ, *n, *n)?,
                        (false, false) => Operator::Dense(point_sampled(occ, p.fraction, p.falloff_distance)?),
                        (false, true) => Operator::Dense(point_sampled_2d(occ, p.fraction, p.falloff_distance)?),
                    });
                }
                Operator::Stack(ops)
            }
            Self::PointSampled {
                depth,
                falloff_distance,
                ..
            } => Operator::Dense(point_sampled(occ, *depth, *falloff_distance)?),
            Self::StretchedToeplitz { ns, no } => Operator::Toeplitz(Toeplitz {
                rows: *no,
                cols: *ns,
                c: (0..ns + no - 1).map(|k| occ.cell(k)).collect(),
                scale: 1.0 / *ns as f64,
            }),
            Self::Circulant { .. } | Self::HalfwayToeplitz { .. } => halfway_1d(occ),
            Self::PointSampled2D {
                depth,
                falloff_distance,
                ..
            } => Operator::Dense(point_sampled_2d(occ, *depth, *falloff_distance)?),
            Self::ConvWindow2D { ns, no } => conv_window_2d(occ, *ns, *no)?,
            Self::Separable { n, repeat } => {
                let Some((r, c)) = rank_one(occ.cells(), occ.side()) else {
                    return Err(SceneError::Internal(
                        "the separable recipe needs a rank-1 mask; this one has rank > 1".into(),
                    ));
                };
                Operator::Separable(Separable {
                    u: Box::new(halfway_1d(&Occluder::line(r, *n, *repeat)?)),
                    v: Box::new(halfway_1d(&Occluder::line(c, *n, *repeat)?)),
                })
            }
            Self::Circulant2D { n } => {
                let n = *n;
                Operator::Circulant2D(Circulant2D {
                    rows: n,
                    cols: n,
                    mask: (0..n * n).map(|q| occ.cell_2d(q / n + n - 1, q % n + n - 1)).collect(),
                })
            }
            Self::DenseTensor2D { n, repeat } => {
                let n = *n;
                check_dense(n * n, n * n)?;
                Operator::Dense(DMatrix::from_fn(n * n, n * n, |i, j| {
                    let v = if *repeat {
                        // The period cell (j - i - 1) mod n along each axis, as the circulants read it.
                        let (i1, i2, j1, j2) = (i / n, i % n, j / n, j % n);
                        occ.cell_2d(j1 + 2 * n - 1 - i1, j2 + 2 * n - 1 - i2)
                    } else {
                        tensor_entry(occ.cells(), n, false, i, j)
                    };
                    v / (n * n) as f64
                }))
            }
        })
    }
}
