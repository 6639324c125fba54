//! PyTorch's legacy checkpoint format (torch < 1.6, `_legacy_save` in
//! torch/serialization.py), in which c3d-pytorch published its Sports-1M
//! weights (`c3d.pickle`). candle reads only the zip format, so this reads the
//! legacy one with candle's pickle machine (`candle_core::pickle::Stack`):
//!
//! 1. pickle: the magic number 0x1950a86a20f9469cfc6c;
//! 2. pickle: the protocol version 1001;
//! 3. pickle: sys info (`little_endian`, type sizes);
//! 4. pickle: the state dict; each tensor a `_rebuild_tensor_v2` (or the older
//!    `_rebuild_tensor`) call on a storage persistent id
//!    `('storage', <class FloatStorage>, key, location, numel, view_metadata)`;
//! 5. pickle: the sorted storage keys;
//! 6. per key: numel as little-endian i64, then the raw elements.
//!
//! Written here because no maintained crate reads this format.

use std::collections::HashMap;
use std::io::Cursor;

use candle_core::pickle::{Object, Stack};
use candle_core::{DType, Device, Tensor};

/// Protocol-2 pickle of the magic number (PROTO 2, LONG1 10 bytes, STOP).
const MAGIC: [u8; 15] = [
    0x80, 0x02, 0x8a, 0x0a, 0x6c, 0xfc, 0x9c, 0x46, 0xf9, 0x20, 0x6a, 0xa8, 0x50, 0x19, 0x2e,
];

type R<T> = std::result::Result<T, String>;

fn next_pickle(cur: &mut Cursor<&[u8]>, what: &str) -> R<Object> {
    let mut st = Stack::empty();
    st.read_loop(cur).map_err(|e| {
        format!("truncated or corrupt PyTorch legacy checkpoint at the {what} ({e})")
    })?;
    st.finalize()
        .map_err(|e| format!("empty pickle for the {what} ({e})"))
}

fn ints(o: Object, what: &str) -> R<Vec<usize>> {
    match o {
        Object::Tuple(v) | Object::List(v) => v
            .into_iter()
            .map(|x| match x {
                Object::Int(i) if i >= 0 => Ok(i as usize),
                Object::Long(i) if i >= 0 => Ok(i as usize),
                other => Err(format!("{what}: expected a size, found {other:?}")),
            })
            .collect(),
        other => Err(format!("{what}: expected a tuple, found {other:?}")),
    }
}

fn int(o: Object, what: &str) -> R<usize> {
    match o {
        Object::Int(i) if i >= 0 => Ok(i as usize),
        Object::Long(i) if i >= 0 => Ok(i as usize),
        other => Err(format!("{what}: expected an integer, found {other:?}")),
    }
}

/// (storage key, dtype, offset, shape, stride) of one pickled tensor.
struct TensorRef {
    key: String,
    dtype: DType,
    offset: usize,
    shape: Vec<usize>,
    stride: Vec<usize>,
}

fn tensor_ref(name: &str, o: Object) -> R<Option<TensorRef>> {
    let (callable, args) = match o {
        Object::Reduce { callable, args } => (*callable, *args),
        _ => return Ok(None), // not a tensor (e.g. a version counter)
    };
    match &callable {
        Object::Class {
            module_name,
            class_name,
        } if module_name == "torch._utils"
            && (class_name == "_rebuild_tensor_v2" || class_name == "_rebuild_tensor") => {}
        _ => return Ok(None),
    }
    let mut args = match args {
        Object::Tuple(a) if a.len() >= 4 => a,
        other => return Err(format!("{name}: unexpected tensor arguments {other:?}")),
    };
    let stride = ints(args.remove(3), name)?;
    let shape = ints(args.remove(2), name)?;
    let offset = int(args.remove(1), name)?;
    let storage = match args.remove(0) {
        Object::PersistentLoad(b) => *b,
        other => return Err(format!("{name}: expected a storage, found {other:?}")),
    };
    let mut st = match storage {
        Object::Tuple(t) if t.len() >= 5 => t,
        other => return Err(format!("{name}: unexpected storage id {other:?}")),
    };
    let key = match st.remove(2) {
        Object::Unicode(s) => s,
        other => return Err(format!("{name}: storage key {other:?}")),
    };
    let dtype = match st.remove(1) {
        Object::Class { class_name, .. } => match class_name.as_str() {
            "FloatStorage" => DType::F32,
            "DoubleStorage" => DType::F64,
            "HalfStorage" => DType::F16,
            // BatchNorm's `num_batches_tracked` counters (read as f32)
            "LongStorage" => DType::I64,
            other => return Err(format!("{name}: unsupported storage type {other}")),
        },
        other => return Err(format!("{name}: storage type {other:?}")),
    };
    if shape.len() != stride.len() {
        return Err(format!(
            "{name}: shape {shape:?} and stride {stride:?} differ in rank"
        ));
    }
    Ok(Some(TensorRef {
        key,
        dtype,
        offset,
        shape,
        stride,
    }))
}

fn to_f32(dtype: DType, raw: &[u8]) -> Vec<f32> {
    match dtype {
        DType::F64 => raw
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8])) as f32)
            .collect(),
        DType::F16 => raw
            .chunks_exact(2)
            .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
            .collect(),
        DType::I64 => raw
            .chunks_exact(8)
            .map(|b| i64::from_le_bytes(b.try_into().unwrap_or([0; 8])) as f32)
            .collect(),
        _ => raw
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect(),
    }
}

/// Reads every tensor of a legacy checkpoint, as f32.
pub fn read(bytes: &[u8]) -> R<Vec<(String, Tensor)>> {
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return Err(
            "neither a zip-format nor a legacy PyTorch checkpoint (no magic number); is the file complete?"
                .into(),
        );
    }
    let mut cur = Cursor::new(&bytes[MAGIC.len()..]);
    match next_pickle(&mut cur, "protocol version")? {
        Object::Int(1001) => {}
        other => return Err(format!("unsupported legacy protocol version {other:?}")),
    }
    if let Object::Dict(info) = next_pickle(&mut cur, "sys info")? {
        for (k, v) in info {
            if k == Object::Unicode("little_endian".into()) && v == Object::Bool(false) {
                return Err(
                    "saved on a big-endian machine; re-save it on a little-endian one".into(),
                );
            }
        }
    }
    let dict = match next_pickle(&mut cur, "state dict")? {
        Object::Dict(d) => d,
        other => {
            return Err(format!(
                "expected a state dict (name -> tensor), found {}",
                format!("{other:?}").chars().take(120).collect::<String>()
            ));
        }
    };
    let mut refs = Vec::new();
    for (k, v) in dict {
        let name = match k {
            Object::Unicode(s) => s,
            _ => continue,
        };
        if let Some(r) = tensor_ref(&name, v)? {
            refs.push((name, r));
        }
    }
    let keys = match next_pickle(&mut cur, "storage keys")? {
        Object::List(v) | Object::Tuple(v) => v
            .into_iter()
            .map(|k| match k {
                Object::Unicode(s) => Ok(s),
                other => Err(format!("storage key {other:?}")),
            })
            .collect::<R<Vec<_>>>()?,
        other => return Err(format!("expected the storage key list, found {other:?}")),
    };
    let dtypes: HashMap<&str, DType> = refs
        .iter()
        .map(|(_, r)| (r.key.as_str(), r.dtype))
        .collect();
    let mut pos = MAGIC.len() + cur.position() as usize;
    let mut storages: HashMap<String, Vec<f32>> = HashMap::new();
    for key in keys {
        let dtype = dtypes.get(key.as_str()).copied().unwrap_or(DType::F32);
        let head = bytes
            .get(pos..pos + 8)
            .ok_or_else(|| format!("truncated: storage {key} is missing"))?;
        let n = i64::from_le_bytes(head.try_into().unwrap_or([0; 8]));
        let n = usize::try_from(n).map_err(|_| format!("storage {key}: bad size {n}"))?;
        pos += 8;
        let len = n
            .checked_mul(dtype.size_in_bytes())
            .ok_or_else(|| format!("storage {key}: bad size {n}"))?;
        let raw = bytes.get(pos..pos + len).ok_or_else(|| {
            format!(
                "truncated: storage {key} needs {len} bytes, {} remain",
                bytes.len().saturating_sub(pos)
            )
        })?;
        pos += len;
        storages.insert(key, to_f32(dtype, raw));
    }
    let mut out = Vec::with_capacity(refs.len());
    for (name, r) in refs {
        let data = storages
            .get(&r.key)
            .ok_or_else(|| format!("{name}: storage {} is not in the file", r.key))?;
        let numel: usize = r.shape.iter().product();
        let mut vals = Vec::with_capacity(numel);
        let mut idx = vec![0usize; r.shape.len()];
        for _ in 0..numel {
            let at = r.offset + idx.iter().zip(&r.stride).map(|(i, s)| i * s).sum::<usize>();
            vals.push(
                *data
                    .get(at)
                    .ok_or_else(|| format!("{name}: view runs past its storage"))?,
            );
            for d in (0..idx.len()).rev() {
                idx[d] += 1;
                if idx[d] < r.shape[d] {
                    break;
                }
                idx[d] = 0;
            }
        }
        let t = Tensor::from_vec(vals, r.shape.as_slice(), &Device::Cpu)
            .map_err(|e| format!("{name}: {e}"))?;
        out.push((name, t));
    }
    Ok(out)
}
