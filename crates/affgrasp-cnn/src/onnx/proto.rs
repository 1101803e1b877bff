//! The subset of the ONNX protobuf schema (`onnx.proto`) this crate reads, decoded from the wire.
//! Field numbers are those of `onnx.proto`; unknown fields are skipped, as protobuf requires.

use super::wire::Fields;
use crate::CnnError;

/// `TensorProto.DataType` values this crate interprets.
pub(crate) const DTYPE_FLOAT: i64 = 1;
pub(crate) const DTYPE_INT64: i64 = 7;

/// The ONNX name of a `TensorProto.DataType`, for error messages.
pub(crate) fn dtype_name(code: i64) -> String {
    let name = match code {
        0 => "UNDEFINED",
        1 => "FLOAT",
        2 => "UINT8",
        3 => "INT8",
        4 => "UINT16",
        5 => "INT16",
        6 => "INT32",
        7 => "INT64",
        8 => "STRING",
        9 => "BOOL",
        10 => "FLOAT16",
        11 => "DOUBLE",
        12 => "UINT32",
        13 => "UINT64",
        16 => "BFLOAT16",
        _ => return format!("data type {code}"),
    };
    name.to_string()
}

#[derive(Debug, Default)]
pub(crate) struct ModelProto<'a> {
    pub(crate) graph: Option<GraphProto<'a>>,
    pub(crate) metadata: Vec<(String, String)>,
}

#[derive(Debug, Default)]
pub(crate) struct GraphProto<'a> {
    pub(crate) nodes: Vec<NodeProto<'a>>,
    pub(crate) initializers: Vec<TensorProto<'a>>,
    pub(crate) inputs: Vec<ValueInfo>,
    pub(crate) outputs: Vec<ValueInfo>,
}

#[derive(Debug, Default)]
pub(crate) struct NodeProto<'a> {
    pub(crate) inputs: Vec<String>,
    pub(crate) outputs: Vec<String>,
    pub(crate) name: String,
    pub(crate) op_type: String,
    pub(crate) domain: String,
    pub(crate) attributes: Vec<AttributeProto<'a>>,
}

#[derive(Debug, Default)]
pub(crate) struct AttributeProto<'a> {
    pub(crate) name: String,
    pub(crate) f: Option<f32>,
    pub(crate) i: Option<i64>,
    pub(crate) s: Option<String>,
    pub(crate) t: Option<TensorProto<'a>>,
    pub(crate) floats: Vec<f32>,
    pub(crate) ints: Vec<i64>,
}

#[derive(Debug, Default, Clone)]
pub(crate) struct TensorProto<'a> {
    pub(crate) name: String,
    pub(crate) dims: Vec<i64>,
    pub(crate) data_type: i64,
    pub(crate) float_data: Vec<f32>,
    pub(crate) int64_data: Vec<i64>,
    pub(crate) raw_data: Option<&'a [u8]>,
    /// `data_location == EXTERNAL`: the values live in another file, which this crate does not read.
    pub(crate) external: bool,
}

/// A graph input or output: its name and, if declared, its shape (`None` = symbolic dimension).
#[derive(Debug, Default)]
pub(crate) struct ValueInfo {
    pub(crate) name: String,
    pub(crate) shape: Option<Vec<Option<i64>>>,
}

pub(crate) fn parse_model(bytes: &[u8]) -> Result<ModelProto<'_>, CnnError> {
    let mut model = ModelProto::default();
    let mut fields = Fields::new(bytes);
    while let Some((field, value)) = fields.next_field()? {
        match field {
            7 => model.graph = Some(parse_graph(value.bytes("ModelProto.graph")?)?),
            14 => {
                let mut entry = Fields::new(value.bytes("ModelProto.metadata_props")?);
                let (mut key, mut val) = (String::new(), String::new());
                while let Some((f, v)) = entry.next_field()? {
                    match f {
                        1 => key = v.string("metadata key")?,
                        2 => val = v.string("metadata value")?,
                        _ => {}
                    }
                }
                model.metadata.push((key, val));
            }
            _ => {}
        }
    }
    Ok(model)
}

fn parse_graph(bytes: &[u8]) -> Result<GraphProto<'_>, CnnError> {
    let mut graph = GraphProto::default();
    let mut fields = Fields::new(bytes);
    while let Some((field, value)) = fields.next_field()? {
        match field {
            1 => graph.nodes.push(parse_node(value.bytes("GraphProto.node")?)?),
            5 => graph.initializers.push(parse_tensor(value.bytes("GraphProto.initializer")?)?),
            11 => graph.inputs.push(parse_value_info(value.bytes("GraphProto.input")?)?),
            12 => graph.outputs.push(parse_value_info(value.bytes("GraphProto.output")?)?),
            15 => return Err(CnnError::UnsupportedGraph("sparse initializers are not supported".into())),
            _ => {}
        }
    }
    Ok(graph)
}

fn parse_node(bytes: &[u8]) -> Result<NodeProto<'_>, CnnError> {
    let mut node = NodeProto::default();
    let mut fields = Fields::new(bytes);
    while let Some((field, value)) = fields.next_field()? {
        match field {
            1 => node.inputs.push(value.string("NodeProto.input")?),
            2 => node.outputs.push(value.string("NodeProto.output")?),
            3 => node.name = value.string("NodeProto.name")?,
            4 => node.op_type = value.string("NodeProto.op_type")?,
            5 => node.attributes.push(parse_attribute(value.bytes("NodeProto.attribute")?)?),
            7 => node.domain = value.string("NodeProto.domain")?,
            _ => {}
        }
    }
    Ok(node)
}

fn parse_attribute(bytes: &[u8]) -> Result<AttributeProto<'_>, CnnError> {
    let mut attr = AttributeProto::default();
    let mut fields = Fields::new(bytes);
    while let Some((field, value)) = fields.next_field()? {
        match field {
            1 => attr.name = value.string("AttributeProto.name")?,
            2 => attr.f = Some(value.float("AttributeProto.f")?),
            3 => attr.i = Some(value.int("AttributeProto.i")?),
            4 => attr.s = Some(value.string("AttributeProto.s")?),
            5 => attr.t = Some(parse_tensor(value.bytes("AttributeProto.t")?)?),
            7 => value.push_floats(&mut attr.floats, "AttributeProto.floats")?,
            8 => value.push_ints(&mut attr.ints, "AttributeProto.ints")?,
            _ => {}
        }
    }
    Ok(attr)
}

pub(crate) fn parse_tensor(bytes: &[u8]) -> Result<TensorProto<'_>, CnnError> {
    let mut t = TensorProto::default();
    let mut fields = Fields::new(bytes);
    while let Some((field, value)) = fields.next_field()? {
        match field {
            1 => value.push_ints(&mut t.dims, "TensorProto.dims")?,
            2 => t.data_type = value.int("TensorProto.data_type")?,
            4 => value.push_floats(&mut t.float_data, "TensorProto.float_data")?,
            7 => value.push_ints(&mut t.int64_data, "TensorProto.int64_data")?,
            8 => t.name = value.string("TensorProto.name")?,
            9 => t.raw_data = Some(value.bytes("TensorProto.raw_data")?),
            14 => t.external = value.int("TensorProto.data_location")? == 1,
            _ => {}
        }
    }
    Ok(t)
}

fn parse_value_info(bytes: &[u8]) -> Result<ValueInfo, CnnError> {
    let mut info = ValueInfo::default();
    let mut fields = Fields::new(bytes);
    while let Some((field, value)) = fields.next_field()? {
        match field {
            1 => info.name = value.string("ValueInfoProto.name")?,
            2 => info.shape = parse_type_shape(value.bytes("ValueInfoProto.type")?)?,
            _ => {}
        }
    }
    Ok(info)
}

/// `TypeProto.tensor_type.shape`, if present.
fn parse_type_shape(bytes: &[u8]) -> Result<Option<Vec<Option<i64>>>, CnnError> {
    let mut shape = None;
    let mut type_fields = Fields::new(bytes);
    while let Some((field, value)) = type_fields.next_field()? {
        if field != 1 {
            continue;
        }
        let mut tensor_fields = Fields::new(value.bytes("TypeProto.tensor_type")?);
        while let Some((f, v)) = tensor_fields.next_field()? {
            if f != 2 {
                continue;
            }
            let mut dims = Vec::new();
            let mut shape_fields = Fields::new(v.bytes("TensorShapeProto")?);
            while let Some((sf, sv)) = shape_fields.next_field()? {
                if sf != 1 {
                    continue;
                }
                let mut dim = None;
                let mut dim_fields = Fields::new(sv.bytes("TensorShapeProto.dim")?);
                while let Some((df, dv)) = dim_fields.next_field()? {
                    if df == 1 {
                        dim = Some(dv.int("dim_value")?);
                    }
                }
                dims.push(dim);
            }
            shape = Some(dims);
        }
    }
    Ok(shape)
}

impl TensorProto<'_> {
    /// The values of a FLOAT tensor (from `raw_data`, little-endian, or `float_data`).
    pub(crate) fn floats(&self) -> Result<Vec<f32>, CnnError> {
        self.check_readable(DTYPE_FLOAT)?;
        Ok(match self.raw_data {
            Some(raw) => {
                if raw.len() % 4 != 0 {
                    return Err(CnnError::OnnxWire(format!("tensor `{}` raw_data has {} bytes", self.name, raw.len())));
                }
                raw.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
            }
            None => self.float_data.clone(),
        })
    }

    /// The values of an INT64 tensor.
    pub(crate) fn ints(&self) -> Result<Vec<i64>, CnnError> {
        self.check_readable(DTYPE_INT64)?;
        Ok(match self.raw_data {
            Some(raw) => {
                if raw.len() % 8 != 0 {
                    return Err(CnnError::OnnxWire(format!("tensor `{}` raw_data has {} bytes", self.name, raw.len())));
                }
                raw.chunks_exact(8).map(|c| i64::from_le_bytes(c.try_into().expect("8 bytes"))).collect()
            }
            None => self.int64_data.clone(),
        })
    }

    fn check_readable(&self, dtype: i64) -> Result<(), CnnError> {
        if self.external {
            return Err(CnnError::UnsupportedGraph(format!(
                "tensor `{}` keeps its data in an external file; save the model with the data inside",
                self.name
            )));
        }
        if self.data_type != dtype {
            return Err(CnnError::UnsupportedDtype { tensor: self.name.clone(), dtype: dtype_name(self.data_type) });
        }
        Ok(())
    }

    /// Dimensions as `usize` (ONNX stores them as int64).
    pub(crate) fn shape(&self) -> Result<Vec<usize>, CnnError> {
        self.dims
            .iter()
            .map(|&d| usize::try_from(d).map_err(|_| CnnError::OnnxWire(format!("tensor `{}` has dimension {d}", self.name))))
            .collect()
    }
}
