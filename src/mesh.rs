//! Triangle meshes: the plain data the GPU draws and the references cast rays against, made by
//! the built-in shapes (`scene`) or read from a glTF file (`model`).

/// A triangle mesh in object space, as the GPU draws it (counter-clockwise from outside).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Per vertex, its position.
    pub positions: Vec<[f32; 3]>,
    /// Per vertex, its unit normal.
    pub normals: Vec<[f32; 3]>,
    /// Per vertex, a colour that multiplies Ka, Kd and the surface colour (glTF COLOR_0);
    /// empty for none.
    pub colours: Vec<[f32; 3]>,
    /// Per vertex, the texture coordinates a base colour texture reads; empty for none.
    pub uvs: Vec<[f32; 2]>,
    /// Three per triangle.
    pub indices: Vec<u32>,
    /// Closed (watertight): back faces are never visible from outside, so they can be culled.
    pub closed: bool,
}

impl Mesh {
    /// Triangles: a third of the indices.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Positions and normals interleaved, as the vertex buffer holds them.
    pub fn interleaved(&self) -> Vec<[f32; 6]> {
        self.positions
            .iter()
            .zip(&self.normals)
            .map(|(p, n)| [p[0], p[1], p[2], n[0], n[1], n[2]])
            .collect()
    }
}
