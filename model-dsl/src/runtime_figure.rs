//! The stick figure of a model: which nodes (the stance foot, the declared points,
//! the bodies' ends and centres of mass) are joined by segments, and where the nodes
//! are at a configuration.
//!
//! The layout is derived once from the model file's declarations
//! (`model_dsl::derive::figure`); [`Model::figure_nodes`](super::Model::figure_nodes)
//! evaluates the node positions, and [`Model::stick_figure`](super::Model::stick_figure)
//! puts the two together.

/// What a segment of the figure stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FigureSegment {
    /// Index of the node it starts from (in [`FigureLayout::nodes`]).
    pub from: usize,
    /// Index of the node it ends at.
    pub to: usize,
    /// The body it draws, if it is (part of) one; `None` for a link between points
    /// that no body's declaration spans.
    pub body: Option<String>,
}

/// The structure of a stick figure: named nodes and the segments and mass dots
/// between them. Node 0 is always the stance foot (the base point, `origin`, at
/// `[0, 0]`); then come the declared points in the order of the model file; then
/// the nodes the bodies add (`BODY.end`, `BODY.com`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FigureLayout {
    /// Node names (`origin`, the declared points, `BODY.end`, `BODY.com`).
    pub nodes: Vec<String>,
    /// How many declared points follow node 0 (nodes `1..=points`).
    pub points: usize,
    /// The segments to draw, in the order they are declared (a point's link to the
    /// point it is built on, then the bodies' own segments).
    pub segments: Vec<FigureSegment>,
    /// Mass dots: the body and the node its centre of mass sits at.
    pub masses: Vec<(String, usize)>,
    /// The node of the contact point (the swing foot); `None` without a `contact`.
    pub contact: Option<usize>,
}

/// Which part of a walker a segment belongs to, for colouring.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Limb {
    /// On the chain from the stance foot towards the contact point, in its first half.
    Stance,
    /// On that chain, in its second half (ending at the swing foot).
    Swing,
    /// Anything else (a torso, a counterweight), or the middle segment of a chain
    /// of odd length.
    Other,
}

impl FigureLayout {
    /// The layout of a model that declares nothing but its contact point: one
    /// segment from the stance foot to the swing foot (the default of
    /// [`Model::figure_layout`](super::Model::figure_layout)), or the bare stance
    /// foot without a contact.
    pub fn contact_only(has_contact: bool) -> Self {
        if !has_contact {
            return FigureLayout {
                nodes: vec!["origin".into()],
                points: 0,
                segments: Vec::new(),
                masses: Vec::new(),
                contact: None,
            };
        }
        FigureLayout {
            nodes: vec!["origin".into(), "contact".into()],
            points: 0,
            segments: vec![FigureSegment {
                from: 0,
                to: 1,
                body: None,
            }],
            masses: Vec::new(),
            contact: Some(1),
        }
    }

    /// The segments on the path from the stance foot (node 0) to the contact
    /// point, in order from the stance foot (empty without a contact or when the
    /// segments do not connect the two).
    pub fn contact_chain(&self) -> Vec<usize> {
        let Some(target) = self.contact else {
            return Vec::new();
        };
        // Breadth-first search over the segments as undirected edges.
        let n = self.nodes.len();
        let mut came: Vec<Option<usize>> = vec![None; n];
        let mut seen = vec![false; n];
        let mut queue = std::collections::VecDeque::from([0usize]);
        if n == 0 {
            return Vec::new();
        }
        seen[0] = true;
        while let Some(a) = queue.pop_front() {
            if a == target {
                break;
            }
            for (k, s) in self.segments.iter().enumerate() {
                let b = if s.from == a {
                    s.to
                } else if s.to == a {
                    s.from
                } else {
                    continue;
                };
                if b < n && !seen[b] {
                    seen[b] = true;
                    came[b] = Some(k);
                    queue.push_back(b);
                }
            }
        }
        if target >= n || !seen[target] {
            return Vec::new();
        }
        let mut path = Vec::new();
        let mut at = target;
        while let Some(k) = came[at] {
            path.push(k);
            let s = &self.segments[k];
            at = if s.to == at { s.from } else { s.to };
        }
        path.reverse();
        path
    }

    /// The limb of every segment: the path from the stance foot to the contact
    /// point is split at its middle (its first half [`Limb::Stance`], its second
    /// [`Limb::Swing`], the middle segment of an odd path [`Limb::Other`]); every
    /// other segment is [`Limb::Other`].
    pub fn limbs(&self) -> Vec<Limb> {
        let mut out = vec![Limb::Other; self.segments.len()];
        let chain = self.contact_chain();
        let n = chain.len();
        for (i, &k) in chain.iter().enumerate() {
            out[k] = if 2 * i + 1 < n {
                Limb::Stance
            } else if 2 * i + 1 > n {
                Limb::Swing
            } else {
                Limb::Other
            };
        }
        out
    }

    /// The index of the node called `name`.
    pub fn node(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n == name)
    }
}

/// A stick figure at one configuration, in the stance-foot frame (the stance foot
/// at the origin, x along the ground, z up).
#[derive(Clone, Debug, PartialEq)]
pub struct StickFigure {
    /// Its structure.
    pub layout: FigureLayout,
    /// The position of every node of the layout, `[x, z]`.
    pub positions: Vec<[f64; 2]>,
}

impl StickFigure {
    /// The declared points, by name, with their positions.
    pub fn points(&self) -> Vec<(&str, [f64; 2])> {
        (1..=self.layout.points)
            .filter_map(|i| Some((self.layout.nodes.get(i)?.as_str(), *self.positions.get(i)?)))
            .collect()
    }

    /// The position of the node called `name` (`origin`, a point, `BODY.end`, …).
    pub fn position(&self, name: &str) -> Option<[f64; 2]> {
        self.positions.get(self.layout.node(name)?).copied()
    }

    /// The end points of every segment, in layout order (a segment naming a node
    /// without a position is left out).
    pub fn segments(&self) -> Vec<[[f64; 2]; 2]> {
        self.layout
            .segments
            .iter()
            .filter_map(|s| Some([*self.positions.get(s.from)?, *self.positions.get(s.to)?]))
            .collect()
    }

    /// The positions of the mass dots.
    pub fn masses(&self) -> Vec<[f64; 2]> {
        self.layout
            .masses
            .iter()
            .filter_map(|(_, i)| self.positions.get(*i).copied())
            .collect()
    }

    /// The contact point's position (`None` without a contact).
    pub fn contact(&self) -> Option<[f64; 2]> {
        self.positions.get(self.layout.contact?).copied()
    }
}
