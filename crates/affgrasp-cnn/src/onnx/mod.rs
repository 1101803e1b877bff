//! ONNX import: recognises the AFF-CNN / CO-CNN graph shape and extracts its weights.
//!
//! Accepted graph (as `torch.onnx.export` writes it, or any framework producing the same ops):
//!
//! ```text
//! input [N, 1, n, n, n] → Conv → Relu → MaxPool → Conv → Relu → MaxPool → Flatten | Reshape
//!   → per head: Gemm | MatMul(+Add) → Relu → Gemm | MatMul(+Add) → Softmax → graph output
//! ```
//!
//! `Relu` and `MaxPool` may come in either order (they commute exactly), `Identity` nodes are
//! skipped, weights may be initializers or `Constant` nodes. Convs must be stride 1, dilation 1,
//! group 1, with equal explicit pads; MaxPools have no padding and both use the same `ceil_mode`,
//! which becomes the architecture's [`PoolRounding`]. Gemm must have `alpha = beta = 1` and
//! `transA = 0`. Each head is named after its graph output; its labels are read from the model
//! metadata entry `affgrasp.labels.<head>` (comma-separated) when present, else they are the
//! output indices `0`, `1`, ...

mod proto;
mod wire;

use crate::{Architecture, CnnError, ConvSpec, HeadSpec, NetworkKind, NetworkWeights, PoolRounding, PoolSpec};
use proto::{parse_model, AttributeProto, NodeProto, TensorProto};
use std::collections::HashMap;

/// The metadata key prefix that carries a head's label names.
pub const LABELS_METADATA_PREFIX: &str = "affgrasp.labels.";

/// A weight tensor pulled out of the graph, with the ONNX name it came from.
struct Extracted {
    onnx_name: String,
    shape: Vec<usize>,
    values: Vec<f32>,
}

struct Graph<'a> {
    nodes: &'a [NodeProto<'a>],
    consumers: HashMap<&'a str, Vec<usize>>,
    constants: HashMap<String, TensorProto<'a>>,
    outputs: Vec<&'a str>,
}

fn unsupported(msg: String) -> CnnError {
    CnnError::UnsupportedGraph(msg)
}

fn attr<'n>(node: &'n NodeProto, name: &str) -> Option<&'n AttributeProto<'n>> {
    node.attributes.iter().find(|a| a.name == name)
}

fn int_attr(node: &NodeProto, name: &str, default: i64) -> i64 {
    attr(node, name).and_then(|a| a.i).unwrap_or(default)
}

fn ints_attr(node: &NodeProto, name: &str) -> Option<Vec<i64>> {
    attr(node, name).map(|a| a.ints.clone())
}

fn describe(node: &NodeProto) -> String {
    if node.name.is_empty() {
        format!("{} node", node.op_type)
    } else {
        format!("{} node `{}`", node.op_type, node.name)
    }
}

/// All entries equal to one non-negative value (a cubic kernel, equal pads, ...).
fn uniform(values: &[i64], count: usize, what: &str, node: &NodeProto) -> Result<usize, CnnError> {
    match values.first() {
        Some(&v) if values.len() == count && values.iter().all(|&x| x == v) && v >= 0 => Ok(v as usize),
        _ => Err(unsupported(format!("{}: {what} {values:?} must be {count} equal non-negative values", describe(node)))),
    }
}

impl<'a> Graph<'a> {
    fn new(graph: &'a proto::GraphProto<'a>) -> Result<Self, CnnError> {
        let mut constants: HashMap<String, TensorProto<'a>> = graph.initializers.iter().map(|t| (t.name.clone(), t.clone())).collect();
        let mut consumers: HashMap<&str, Vec<usize>> = HashMap::new();
        for (i, node) in graph.nodes.iter().enumerate() {
            if !node.domain.is_empty() && node.domain != "ai.onnx" {
                return Err(unsupported(format!("{} is in domain `{}`", describe(node), node.domain)));
            }
            if node.op_type == "Constant" {
                let value = attr(node, "value")
                    .and_then(|a| a.t.clone())
                    .ok_or_else(|| unsupported(format!("{} has no tensor `value`", describe(node))))?;
                let name = node.outputs.first().cloned().unwrap_or_default();
                constants.insert(name.clone(), TensorProto { name, ..value });
                continue;
            }
            if node.outputs.is_empty() {
                return Err(unsupported(format!("{} has no output", describe(node))));
            }
            for input in &node.inputs {
                consumers.entry(input.as_str()).or_default().push(i);
            }
        }
        let outputs = graph.outputs.iter().map(|o| o.name.as_str()).collect();
        Ok(Graph { nodes: &graph.nodes, consumers, constants, outputs })
    }

    /// The nodes that read `tensor`, looking through `Identity` nodes.
    fn readers(&self, tensor: &str) -> Vec<&'a NodeProto<'a>> {
        let mut found = Vec::new();
        for &i in self.consumers.get(tensor).map(Vec::as_slice).unwrap_or(&[]) {
            let node = &self.nodes[i];
            if node.op_type == "Identity" {
                found.extend(self.readers(&node.outputs[0]));
            } else {
                found.push(node);
            }
        }
        found
    }

    /// The single node that reads `tensor`, which must be `op` (one of `ops`).
    fn next(&self, tensor: &str, ops: &[&str]) -> Result<&'a NodeProto<'a>, CnnError> {
        match self.readers(tensor).as_slice() {
            [node] if ops.contains(&node.op_type.as_str()) => Ok(node),
            [node] => Err(unsupported(format!("expected {} after `{tensor}`, found {}", ops.join(" or "), describe(node)))),
            [] => Err(unsupported(format!("expected {} after `{tensor}`, but nothing reads it", ops.join(" or ")))),
            many => Err(unsupported(format!("`{tensor}` is read by {} nodes, expected one {}", many.len(), ops.join(" or ")))),
        }
    }

    fn constant(&self, node: &NodeProto, input: usize) -> Result<&TensorProto<'a>, CnnError> {
        let name = node
            .inputs
            .get(input)
            .filter(|n| !n.is_empty())
            .ok_or_else(|| unsupported(format!("{} lacks input {input}", describe(node))))?;
        self.constants.get(name).ok_or_else(|| unsupported(format!("{} input `{name}` is not a constant weight", describe(node))))
    }

    fn extract(&self, node: &NodeProto, input: usize) -> Result<Extracted, CnnError> {
        let t = self.constant(node, input)?;
        let (shape, values) = (t.shape()?, t.floats()?);
        let expected = shape.iter().try_fold(1usize, |n, &d| n.checked_mul(d));
        if expected != Some(values.len()) {
            return Err(CnnError::OnnxWire(format!("tensor `{}` has shape {shape:?} but holds {} values", t.name, values.len())));
        }
        Ok(Extracted { onnx_name: t.name.clone(), shape, values })
    }

    /// A Conv node reading `input`: its spec, weight, bias and output name.
    fn conv(&self, input: &str) -> Result<(ConvSpec, Extracted, Extracted, &'a str), CnnError> {
        let node = self.next(input, &["Conv"])?;
        let weight = self.extract(node, 1)?;
        let [channels, _, k, kh, kw] = weight.shape[..] else {
            return Err(unsupported(format!("{}: weight `{}` is not 5-D", describe(node), weight.onnx_name)));
        };
        if k != kh || k != kw {
            return Err(unsupported(format!("{}: kernel {k}×{kh}×{kw} is not cubic", describe(node))));
        }
        if let Some(shape) = ints_attr(node, "kernel_shape") {
            if uniform(&shape, 3, "kernel_shape", node)? != k {
                return Err(unsupported(format!("{}: kernel_shape {shape:?} disagrees with the weight", describe(node))));
            }
        }
        for (name, required) in [("strides", 1), ("dilations", 1)] {
            if let Some(v) = ints_attr(node, name) {
                if uniform(&v, 3, name, node)? != required {
                    return Err(unsupported(format!("{}: {name} {v:?} must all be {required}", describe(node))));
                }
            }
        }
        if int_attr(node, "group", 1) != 1 {
            return Err(unsupported(format!("{}: grouped convolution is not supported", describe(node))));
        }
        check_no_auto_pad(node)?;
        let padding = match ints_attr(node, "pads") {
            Some(p) => uniform(&p, 6, "pads", node)?,
            None => 0,
        };
        let bias = match node.inputs.get(2).filter(|n| !n.is_empty()) {
            Some(_) => self.extract(node, 2)?,
            None => Extracted { onnx_name: format!("{} (no bias)", describe(node)), shape: vec![channels], values: vec![0.0; channels] },
        };
        Ok((ConvSpec { channels, kernel: k, padding }, weight, bias, &node.outputs[0]))
    }

    /// Relu and MaxPool after `input`, in either order: the pool, its rounding and the output.
    fn relu_and_pool(&self, input: &str) -> Result<(PoolSpec, PoolRounding, &'a str), CnnError> {
        let first = self.next(input, &["Relu", "MaxPool"])?;
        let second = self.next(&first.outputs[0], &[if first.op_type == "Relu" { "MaxPool" } else { "Relu" }])?;
        let pool = if first.op_type == "MaxPool" { first } else { second };
        let kernel = uniform(&ints_attr(pool, "kernel_shape").unwrap_or_default(), 3, "kernel_shape", pool)?;
        let stride = match ints_attr(pool, "strides") {
            Some(s) => uniform(&s, 3, "strides", pool)?,
            None => 1,
        };
        if let Some(p) = ints_attr(pool, "pads") {
            if uniform(&p, 6, "pads", pool)? != 0 {
                return Err(unsupported(format!("{}: padded pooling is not supported", describe(pool))));
            }
        }
        if let Some(d) = ints_attr(pool, "dilations") {
            if uniform(&d, 3, "dilations", pool)? != 1 {
                return Err(unsupported(format!("{}: dilated pooling is not supported", describe(pool))));
            }
        }
        check_no_auto_pad(pool)?;
        if pool.outputs.len() > 1 && !self.readers(&pool.outputs[1]).is_empty() {
            return Err(unsupported(format!("{}: its Indices output is used", describe(pool))));
        }
        let rounding = if int_attr(pool, "ceil_mode", 0) != 0 { PoolRounding::Ceil } else { PoolRounding::Floor };
        Ok((PoolSpec { kernel, stride }, rounding, &second.outputs[0]))
    }

    /// A fully connected layer reading `input`: weight as `[out][in]`, bias, output name.
    fn dense(&self, input: &str) -> Result<(Extracted, Extracted, &'a str), CnnError> {
        self.dense_at(self.next(input, &["Gemm", "MatMul"])?)
    }

    /// The fully connected layer that starts at `node` (a Gemm or MatMul).
    fn dense_at(&self, node: &'a NodeProto<'a>) -> Result<(Extracted, Extracted, &'a str), CnnError> {
        if node.op_type != "Gemm" && node.op_type != "MatMul" {
            return Err(unsupported(format!("expected Gemm or MatMul after the flattened features, found {}", describe(node))));
        }
        let weight = self.extract(node, 1)?;
        let [rows, cols] = weight.shape[..] else {
            return Err(unsupported(format!("{}: weight `{}` is not 2-D", describe(node), weight.onnx_name)));
        };
        let transposed = node.op_type == "Gemm" && int_attr(node, "transB", 0) != 0;
        if node.op_type == "Gemm" {
            let alpha = attr(node, "alpha").and_then(|a| a.f).unwrap_or(1.0);
            let beta = attr(node, "beta").and_then(|a| a.f).unwrap_or(1.0);
            if alpha != 1.0 || beta != 1.0 || int_attr(node, "transA", 0) != 0 {
                return Err(unsupported(format!("{}: needs alpha = beta = 1 and transA = 0", describe(node))));
            }
        }
        // Stored [in][out] unless transB: bring it to [out][in].
        let weight = if transposed {
            weight
        } else {
            let mut values = vec![0.0; weight.values.len()];
            for r in 0..rows {
                for c in 0..cols {
                    values[c * rows + r] = weight.values[r * cols + c];
                }
            }
            Extracted { onnx_name: weight.onnx_name, shape: vec![cols, rows], values }
        };
        let out_features = weight.shape[0];
        let no_bias = |what: String| Extracted { onnx_name: what, shape: vec![out_features], values: vec![0.0; out_features] };
        let (bias, output) = if node.op_type == "Gemm" {
            let bias = match node.inputs.get(2).filter(|n| !n.is_empty()) {
                Some(_) => self.extract(node, 2)?,
                None => no_bias(format!("{} (no bias)", describe(node))),
            };
            (bias, node.outputs[0].as_str())
        } else {
            match self.readers(&node.outputs[0]).as_slice() {
                [add] if add.op_type == "Add" => {
                    let other = usize::from(add.inputs[0] == node.outputs[0]);
                    (self.extract(add, other)?, add.outputs[0].as_str())
                }
                _ => (no_bias(format!("{} (no bias)", describe(node))), node.outputs[0].as_str()),
            }
        };
        // A [1, out] bias broadcasts like [out].
        let bias = Extracted { shape: vec![bias.values.len()], ..bias };
        Ok((weight, bias, output))
    }

    /// Flatten(axis 1) or a 2-D Reshape after `input`; returns its output.
    fn flatten(&self, input: &str) -> Result<&'a str, CnnError> {
        let node = self.next(input, &["Flatten", "Reshape"])?;
        if node.op_type == "Flatten" {
            if int_attr(node, "axis", 1) != 1 {
                return Err(unsupported(format!("{}: axis must be 1", describe(node))));
            }
        } else {
            let shape = self.constant(node, 1)?.ints()?;
            if shape.len() != 2 || ![0, -1, 1].contains(&shape[0]) {
                return Err(unsupported(format!("{}: target shape {shape:?} is not [batch, features]", describe(node))));
            }
        }
        Ok(&node.outputs[0])
    }
}

fn check_no_auto_pad(node: &NodeProto) -> Result<(), CnnError> {
    match attr(node, "auto_pad").and_then(|a| a.s.as_deref()) {
        None | Some("NOTSET") => Ok(()),
        Some(other) => Err(unsupported(format!("{}: auto_pad {other} is not supported, use explicit pads", describe(node)))),
    }
}

/// Reads an ONNX model and returns the architecture it encodes and its weights.
pub fn architecture_from_onnx(bytes: &[u8]) -> Result<(Architecture, NetworkWeights), CnnError> {
    let model = parse_model(bytes)?;
    let graph_proto = model.graph.as_ref().ok_or_else(|| CnnError::OnnxWire("the model has no graph".into()))?;
    let graph = Graph::new(graph_proto)?;
    let data_inputs: Vec<_> = graph_proto.inputs.iter().filter(|i| !graph.constants.contains_key(&i.name)).collect();
    let [input] = data_inputs[..] else {
        return Err(unsupported(format!("expected one data input, found {}", data_inputs.len())));
    };
    let grid_size = match input.shape.as_deref() {
        Some([_, Some(1), Some(x), Some(y), Some(z)]) if x == y && y == z && *x > 0 => *x as usize,
        shape => return Err(unsupported(format!("input `{}` must have static shape [N, 1, n, n, n], found {shape:?}", input.name))),
    };

    let mut tensors: Vec<(String, Extracted)> = Vec::new();
    let (conv1, w1, b1, out) = graph.conv(&input.name)?;
    let (pool1, rounding1, out) = graph.relu_and_pool(out)?;
    let (conv2, w2, b2, out) = graph.conv(out)?;
    let (pool2, rounding2, out) = graph.relu_and_pool(out)?;
    if rounding1 != rounding2 {
        return Err(unsupported("the two MaxPools use different ceil_mode".into()));
    }
    let flat = graph.flatten(out)?;
    tensors.extend([("conv1.weight".into(), w1), ("conv1.bias".into(), b1), ("conv2.weight".into(), w2), ("conv2.bias".into(), b2)]);

    let mut heads = Vec::new();
    let head_inputs = graph.readers(flat);
    for start in &head_inputs {
        let (fc1_w, fc1_b, hidden_out) = graph.dense_at(start)?;
        let relu = graph.next(hidden_out, &["Relu"])?;
        let (fc2_w, fc2_b, logits) = graph.dense(&relu.outputs[0])?;
        let softmax = graph.next(logits, &["Softmax"])?;
        let axis = int_attr(softmax, "axis", 1);
        if axis != 1 && axis != -1 {
            return Err(unsupported(format!("{}: axis {axis} is not the class axis", describe(softmax))));
        }
        let name = graph_output_name(&graph, &softmax.outputs[0])?;
        let (hidden, count) = (fc1_w.shape[0], fc2_w.shape[0]);
        let labels = match model.metadata.iter().find(|(k, _)| *k == format!("{LABELS_METADATA_PREFIX}{name}")) {
            Some((_, v)) => v.split(',').map(|s| s.trim().to_string()).collect(),
            None => (0..count).map(|i| i.to_string()).collect(),
        };
        for (suffix, t) in [("fc1.weight", fc1_w), ("fc1.bias", fc1_b), ("fc2.weight", fc2_w), ("fc2.bias", fc2_b)] {
            tensors.push((format!("{name}.{suffix}"), t));
        }
        heads.push(HeadSpec { name, hidden, labels });
    }
    let kind = match heads.len() {
        1 => NetworkKind::AffCnn,
        2 => NetworkKind::CoCnn,
        n => return Err(unsupported(format!("the flattened features feed {n} heads, expected 1 or 2"))),
    };
    let arch = Architecture { kind, grid_size, conv1, pool1, conv2, pool2, pool_rounding: rounding1, heads };
    let mut by_slot: HashMap<String, Extracted> = tensors.into_iter().collect();
    let onnx_names: HashMap<String, String> = by_slot.iter().map(|(k, v)| (k.clone(), v.onnx_name.clone())).collect();
    let weights = NetworkWeights::gather(&arch, |slot| Ok(by_slot.remove(&slot.name).map(|t| (t.shape, t.values))))
        .map_err(|e| name_onnx_tensor(e, &onnx_names))?;
    Ok((arch, weights))
}

/// The graph output that `tensor` is (directly or through Identity nodes).
fn graph_output_name(graph: &Graph, tensor: &str) -> Result<String, CnnError> {
    if graph.outputs.contains(&tensor) {
        return Ok(tensor.to_string());
    }
    for node in graph.consumers.get(tensor).into_iter().flatten().map(|&i| &graph.nodes[i]) {
        if node.op_type == "Identity" {
            if let Ok(name) = graph_output_name(graph, &node.outputs[0]) {
                return Ok(name);
            }
        }
    }
    Err(unsupported(format!("Softmax output `{tensor}` is not a graph output")))
}

/// Adds the ONNX initializer name to errors that name a tensor by its slot.
fn name_onnx_tensor(err: CnnError, onnx_names: &HashMap<String, String>) -> CnnError {
    let rename = |t: String| match onnx_names.get(&t) {
        Some(onnx) if *onnx != t => format!("{t} (ONNX `{onnx}`)"),
        _ => t,
    };
    match err {
        CnnError::ShapeMismatch { tensor, expected, found } => CnnError::ShapeMismatch { tensor: rename(tensor), expected, found },
        CnnError::NonFiniteWeight { tensor, index, value } => CnnError::NonFiniteWeight { tensor: rename(tensor), index, value },
        other => other,
    }
}
