"""Dense heads as Gemm: a convolution whose kernel covers its whole (unpadded) input, such as the
face mesh's 1404-output head on a 3×3 map, is a matrix-vector product. As a Conv, onnxruntime
expands the input and runs a GEMM with the 1404×288 weights unpacked on every call; as a Gemm with
constant weights it packs them once at load time (measured in onnxruntime-web, one thread: 463 µs
→ 206 µs for that head). Reshape → Gemm (transB, bias) → Reshape; the arithmetic is the same.

Only single-group convolutions with constant weights are rewritten; the twin (grouped) heads that
`merge_branches.py` makes are left as they are.

Example:
    model = dense_heads_as_gemm(model)                 # every such head
    model = dense_heads_as_gemm(model, min_outputs=64)  # only heads at least this wide (default 16)
"""
import numpy as np
import onnx
from onnx import helper, numpy_helper, shape_inference


def dense_heads_as_gemm(model: onnx.ModelProto, min_outputs: int = 16) -> onnx.ModelProto:
    inferred = shape_inference.infer_shapes(model)
    shapes = {v.name: [d.dim_value for d in v.type.tensor_type.shape.dim]
              for v in [*inferred.graph.value_info, *inferred.graph.input, *inferred.graph.output]}
    g = model.graph
    weights = {t.name: t for t in g.initializer}
    nodes = []
    for node in g.node:
        attrs = {a.name: helper.get_attribute_value(a) for a in node.attribute}
        w = numpy_helper.to_array(weights[node.input[1]]) if node.op_type == "Conv" and node.input[1] in weights else None
        x = shapes.get(node.input[0]) if w is not None else None
        dense = (w is not None and attrs.get("group", 1) == 1 and not any(attrs.get("pads", [0]))
                 and x is not None and len(x) == 4 and x[0] == 1 and x[2:] == list(w.shape[2:])
                 and all(d == 1 for d in attrs.get("dilations", [1])) and w.shape[0] >= min_outputs)
        if not dense:
            nodes.append(node)
            continue
        m, k = w.shape[0], int(np.prod(w.shape[1:]))
        base = node.output[0]
        g.initializer.extend([
            numpy_helper.from_array(w.reshape(m, k), f"{base}_gemm_w"),
            numpy_helper.from_array(np.array([1, k], np.int64), f"{base}_gemm_in"),
            numpy_helper.from_array(np.array([1, m, 1, 1], np.int64), f"{base}_gemm_out"),
        ])
        nodes += [
            helper.make_node("Reshape", [node.input[0], f"{base}_gemm_in"], [f"{base}_flat"]),
            helper.make_node("Gemm", [f"{base}_flat", f"{base}_gemm_w", *node.input[2:3]], [f"{base}_dense"], transB=1),
            helper.make_node("Reshape", [f"{base}_dense", f"{base}_gemm_out"], [base]),
        ]
    used = {i for n in nodes for i in n.input}
    kept = [t for t in g.initializer if t.name in used]
    del g.node[:]
    g.node.extend(nodes)
    del g.initializer[:]
    g.initializer.extend(kept)
    return model
