//! Writing scenes as glTF 2.0 binary files (`.glb`): one mesh of positions, normals-free, with
//! `u16` or `u32` indices. The bytes depend only on the scene, so a fresh generation equals the
//! committed files.

use std::path::Path;

use crate::scenes::Scene;

fn pad(buf: &mut Vec<u8>, byte: u8) {
    while !buf.len().is_multiple_of(4) {
        buf.push(byte);
    }
}

/// The scene as GLB bytes.
#[must_use]
pub fn scene_glb(scene: &Scene) -> Vec<u8> {
    let mut bin = Vec::new();
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for v in &scene.vertices {
        for (k, c) in v.to_array().iter().enumerate() {
            bin.extend_from_slice(&c.to_le_bytes());
            lo[k] = lo[k].min(*c);
            hi[k] = hi[k].max(*c);
        }
    }
    let positions_len = bin.len();
    let wide = scene.vertices.len() > usize::from(u16::MAX);
    for t in &scene.triangles {
        for &i in t {
            if wide {
                bin.extend_from_slice(&i.to_le_bytes());
            } else {
                bin.extend_from_slice(&(i as u16).to_le_bytes());
            }
        }
    }
    let indices_len = bin.len() - positions_len;
    pad(&mut bin, 0);
    let json = format!(
        concat!(
            r#"{{"asset":{{"version":"2.0","generator":"predict-eval"}},"scene":0,"scenes":[{{"nodes":[0]}}],"#,
            r#""nodes":[{{"name":"{name}","mesh":0}}],"meshes":[{{"name":"{name}","primitives":[{{"attributes":{{"POSITION":0}},"indices":1,"mode":4}}]}}],"#,
            r#""buffers":[{{"byteLength":{blen}}}],"#,
            r#""bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{plen},"target":34962}},{{"buffer":0,"byteOffset":{plen},"byteLength":{ilen},"target":34963}}],"#,
            r#""accessors":[{{"bufferView":0,"componentType":5126,"count":{vcount},"type":"VEC3","min":[{l0},{l1},{l2}],"max":[{h0},{h1},{h2}]}},"#,
            r#"{{"bufferView":1,"componentType":{itype},"count":{icount},"type":"SCALAR"}}]}}"#
        ),
        name = scene.name,
        blen = bin.len(),
        plen = positions_len,
        ilen = indices_len,
        vcount = scene.vertices.len(),
        l0 = lo[0],
        l1 = lo[1],
        l2 = lo[2],
        h0 = hi[0],
        h1 = hi[1],
        h2 = hi[2],
        itype = if wide { 5125 } else { 5123 },
        icount = scene.triangles.len() * 3,
    );
    glb(json.into_bytes(), bin)
}

/// A GLB container around a JSON chunk and a binary chunk (each padded to 4 bytes: JSON with
/// spaces, binary with zeros). The binary chunk's length must already be the buffer's
/// `byteLength` once padded.
#[must_use]
pub fn glb(mut json: Vec<u8>, mut bin: Vec<u8>) -> Vec<u8> {
    pad(&mut json, b' ');
    pad(&mut bin, 0);
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// Writes `bytes` to `path` atomically (a temporary file beside it, then a rename), creating its
/// folder.
///
/// # Errors
/// The I/O error, naming the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("{}: {e}", path.display())
        })
}

/// Writes every scene to `dir/<name>.glb` atomically; returns the paths written.
///
/// # Errors
/// The first I/O error, with the file it concerns.
pub fn write_scenes(scenes: &[Scene], dir: &Path) -> Result<Vec<std::path::PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut written = Vec::new();
    for s in scenes {
        let path = dir.join(format!("{}.glb", s.name));
        write_atomic(&path, &scene_glb(s))?;
        written.push(path);
    }
    Ok(written)
}
