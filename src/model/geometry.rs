//! A glTF primitive's triangles: every accessor checked against its buffer view and buffer
//! before it is read, strips and fans unrolled, indices and positions checked, degenerate
//! triangles dropped, and normals made where the file has none.

use glam::DVec3;
use gltf::mesh::Mode;
use gltf::Semantic;

use super::Failure;
use crate::mesh::Mesh;

/// What reading one primitive found besides its mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PrimitiveStats {
    /// Triangles dropped: zero area, or a repeated index.
    pub degenerate: usize,
    /// Normals made by averaging the faces' (the file had none).
    pub normals_made: bool,
    /// Normals of the file that were zero or not finite, replaced by the faces' average.
    pub normals_replaced: usize,
}

/// Checks that `accessor`'s elements (and its sparse parts) lie within its buffer view and
/// buffer, with a stride no smaller than an element, and returns the bytes it will read.
pub(super) fn check_accessor(accessor: &gltf::Accessor, buffers: &[Vec<u8>], fail: &Failure) -> Result<u64, crate::Error> {
    let pointer = format!("/accessors/{}", accessor.index());
    let element = (accessor.dimensions().multiplicity() * accessor.data_type().size()) as u64;
    let count = accessor.count() as u64;
    let check_view = |view: &gltf::buffer::View, offset: u64, element: u64, stride: u64, count: u64, what: &str| {
        let buffer = view.buffer();
        let held = buffers[buffer.index()].len() as u64;
        let view_end = view.offset() as u64 + view.length() as u64;
        if view_end > buffer.length() as u64 || view_end > held {
            return Err(fail.at(
                &format!("/bufferViews/{}", view.index()),
                format!("bytes {}..{view_end} run past buffer {} ({} bytes)", view.offset(), buffer.index(), held.min(buffer.length() as u64)),
            ));
        }
        if stride < element {
            return Err(fail.at(
                &format!("/bufferViews/{}", view.index()),
                format!("byteStride {stride} is smaller than an element of {pointer}{what} ({element} bytes)"),
            ));
        }
        let end = if count == 0 { offset } else { offset + stride * (count - 1) + element };
        if end > view.length() as u64 {
            return Err(fail.at(
                &pointer,
                format!("{what}count {count} runs past bufferView {} (byteLength {})", view.index(), view.length()),
            ));
        }
        Ok(())
    };
    if let Some(view) = accessor.view() {
        let stride = view.stride().map_or(element, |s| s as u64);
        check_view(&view, accessor.offset() as u64, element, stride, count, "")?;
    }
    if let Some(sparse) = accessor.sparse() {
        let n = sparse.count() as u64;
        if n > count {
            return Err(fail.at(&pointer, format!("sparse count {n} exceeds the accessor's count {count}")));
        }
        let indices = sparse.indices();
        let size = indices.index_type().size() as u64;
        check_view(&indices.view(), indices.offset() as u64, size, size, n, " sparse indices: ")?;
        check_view(&sparse.values().view(), sparse.values().offset() as u64, element, element, n, " sparse values: ")?;
    }
    Ok(count * element)
}

/// The triangle list of a primitive's indices (or of 0..vertices without), unrolled from strips
/// and fans; None for points and lines.
fn triangle_list(mode: Mode, indices: Vec<u32>) -> Option<Vec<u32>> {
    let n = indices.len();
    match mode {
        Mode::Triangles => Some(indices[..n - n % 3].to_vec()),
        // Triangle i of a strip is (i, i+1, i+2), every other one turned so all wind alike.
        Mode::TriangleStrip => Some(
            (0..n.saturating_sub(2))
                .flat_map(|i| if i % 2 == 0 { [indices[i], indices[i + 1], indices[i + 2]] } else { [indices[i + 1], indices[i], indices[i + 2]] })
                .collect(),
        ),
        Mode::TriangleFan => Some((1..n.saturating_sub(1)).flat_map(|i| [indices[0], indices[i], indices[i + 1]]).collect()),
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip => None,
    }
}

/// What a primitive of the file is.
pub(super) enum Primitive {
    /// Triangles: its mesh, and what reading it dropped or repaired.
    Triangles(Mesh, PrimitiveStats),
    /// Points or lines (the mode's name), which are not lit.
    Skipped(&'static str),
}

/// Reads `primitive` (`pointer` is its JSON pointer): its positions and indices checked first,
/// then, for triangles, its normals (made where the file has none or they are unusable), its
/// vertex colours, and the texture coordinates of `uv_set` (the TEXCOORD_n its material's
/// texture reads, if any).
pub(super) fn read_primitive(
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    uv_set: Option<u32>,
    pointer: &str,
    fail: &Failure,
) -> Result<Primitive, crate::error::Error> {
    let reader = primitive.reader(|buffer| buffers.get(buffer.index()).map(Vec::as_slice));
    let unreadable = |what: &str| fail.at(pointer, format!("its {what} cannot be read (a buffer without data?)"));
    let (positions, indices) = positions_and_indices(primitive, &reader, pointer, fail)?;
    let skipped = match primitive.mode() {
        Mode::Points => "POINTS",
        Mode::Lines => "LINES",
        Mode::LineLoop => "LINE_LOOP",
        Mode::LineStrip => "LINE_STRIP",
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan => "",
    };
    let Some(triangles) = triangle_list(primitive.mode(), indices) else { return Ok(Primitive::Skipped(skipped)) };
    let file_normals: Option<Vec<[f32; 3]>> = match reader.read_normals() {
        Some(normals) => Some(normals.collect()),
        None if primitive.get(&Semantic::Normals).is_some() => return Err(unreadable("NORMAL")),
        None => None,
    };
    let mut stats = PrimitiveStats::default();
    let (kept, normals) = triangles_and_normals(&positions, &triangles, file_normals, &mut stats);
    let vertices = positions.len();
    let colours = match reader.read_colors(0) {
        Some(colours) => colours.into_rgb_f32().collect(),
        None if primitive.get(&Semantic::Colors(0)).is_some() => return Err(unreadable("COLOR_0")),
        None => Vec::new(),
    };
    if colours.len() != vertices && !colours.is_empty() {
        return Err(fail.at(pointer, format!("COLOR_0 has {} elements for {vertices} vertices", colours.len())));
    }
    let uvs: Vec<[f32; 2]> = match uv_set {
        Some(set) => match reader.read_tex_coords(set) {
            Some(uvs) => uvs.into_f32().collect(),
            None => return Err(fail.at(pointer, format!("its material's baseColorTexture reads TEXCOORD_{set}, which it does not have"))),
        },
        None => Vec::new(),
    };
    if uvs.len() != vertices && !uvs.is_empty() {
        return Err(fail.at(pointer, format!("TEXCOORD has {} elements for {vertices} vertices", uvs.len())));
    }
    Ok(Primitive::Triangles(Mesh { positions, normals, colours, uvs, indices: kept, closed: false }, stats))
}

/// The primitive's positions, every one finite, and its indices (0.. without), every one a
/// vertex.
fn positions_and_indices<'a, 's, F>(
    primitive: &gltf::Primitive,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    pointer: &str,
    fail: &Failure,
) -> Result<(Vec<[f32; 3]>, Vec<u32>), crate::error::Error>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let Some(position) = primitive.get(&Semantic::Positions) else {
        return Err(fail.at(pointer, "a primitive without POSITION"));
    };
    let unreadable = |what: &str| fail.at(pointer, format!("its {what} cannot be read (a buffer without data?)"));
    let positions: Vec<[f32; 3]> = reader.read_positions().ok_or_else(|| unreadable("POSITION"))?.collect();
    if let Some(k) = positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(fail.at(&format!("/accessors/{}", position.index()), format!("position {k} is not finite: {:?}", positions[k])));
    }
    let vertices = positions.len();
    let indices: Vec<u32> = match reader.read_indices() {
        Some(indices) => indices.into_u32().collect(),
        None if primitive.indices().is_some() => return Err(unreadable("indices")),
        None => (0..vertices as u32).collect(),
    };
    if let Some(k) = indices.iter().position(|&i| i as usize >= vertices) {
        return Err(fail.at(&format!("{pointer}/indices"), format!("index {} at position {k} is beyond the {vertices} vertices", indices[k])));
    }
    Ok((positions, indices))
}

/// The triangles kept (degenerate ones dropped) and each vertex's normal: the file's, or where
/// it has none (or one is zero or not finite) the area-weighted average of the faces'.
fn triangles_and_normals(positions: &[[f32; 3]], triangles: &[u32], file_normals: Option<Vec<[f32; 3]>>, stats: &mut PrimitiveStats) -> (Vec<u32>, Vec<[f32; 3]>) {
    let vertices = positions.len();
    let p = |i: u32| DVec3::from_array(positions[i as usize].map(f64::from));
    let mut kept = Vec::with_capacity(triangles.len());
    let mut face_sums = vec![DVec3::ZERO; vertices];
    let mut first_face = vec![DVec3::ZERO; vertices];
    for t in triangles.chunks_exact(3) {
        // The unnormalised cross product: twice the area, along the face normal.
        let face = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
        if face.length_squared().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            stats.degenerate += 1;
            continue;
        }
        kept.extend_from_slice(t);
        for &i in t {
            face_sums[i as usize] += face;
            if first_face[i as usize] == DVec3::ZERO {
                first_face[i as usize] = face;
            }
        }
    }
    // Area-weighted averages (the sum of the faces' cross products), or where those cancel
    // the first face's normal; a vertex no triangle uses keeps +Y.
    let averaged = |i: usize| {
        let n = face_sums[i].try_normalize().or_else(|| first_face[i].try_normalize()).unwrap_or(DVec3::Y);
        n.as_vec3().to_array()
    };
    let normals = match file_normals {
        Some(normals) => normals
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let length = DVec3::from_array(n.map(f64::from)).length();
                if length.is_finite() && length > 1e-12 {
                    *n
                } else {
                    stats.normals_replaced += 1;
                    averaged(i)
                }
            })
            .collect(),
        None => {
            stats.normals_made = true;
            (0..vertices).map(averaged).collect()
        }
    };
    (kept, normals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_unroll_with_one_winding() {
        let strip = triangle_list(Mode::TriangleStrip, vec![0, 1, 2, 3, 4]).unwrap();
        assert_eq!(strip, vec![0, 1, 2, 2, 1, 3, 2, 3, 4]);
        let fan = triangle_list(Mode::TriangleFan, vec![0, 1, 2, 3]).unwrap();
        assert_eq!(fan, vec![0, 1, 2, 0, 2, 3]);
        assert_eq!(triangle_list(Mode::Triangles, vec![0, 1, 2, 3]).unwrap(), vec![0, 1, 2]);
        assert!(triangle_list(Mode::Lines, vec![0, 1]).is_none());
        assert!(triangle_list(Mode::TriangleStrip, vec![0, 1]).unwrap().is_empty());
    }
}
