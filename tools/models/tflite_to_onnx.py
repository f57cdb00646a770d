"""
Converts MediaPipe's face models (.tflite) to ONNX for onnxruntime-web.

Handles exactly the ops those models use: DEQUANTIZE (fp16 weights, folded into float32
constants), CONV_2D, DEPTHWISE_CONV_2D, PRELU, ADD, SUB, MUL, DIV, SQUARED_DIFFERENCE, RELU,
LOGISTIC, NEG, SQRT, RSQRT, MEAN, SUM, TRANSPOSE, MAX_POOL_2D, PAD, RESHAPE, STRIDED_SLICE and
CONCATENATION, plus the three
MediaPipe custom ops of face_landmark_with_attention (version 2 semantics, written out in ONNX
ops; see `custom_ops.py`). The ONNX graph keeps the TFLite input layout (NHWC) and output shapes;
inside, image tensors are NCHW. A network whose input is not an image (the blendshape network reads
146 points) keeps every tensor as TFLite lays it out; its 1×1 convolutions become MatMul. TF "SAME" padding is asymmetric (the extra pixel goes at the end),
so every padding is written out explicitly. Twin heads (the attention model's two eyes) are then
run as one on grouped convolutions (`merge_branches.py`): the same arithmetic, half the nodes;
dense heads (a kernel over the whole map) become Gemm, whose weights are packed once (`dense_heads.py`).

Usage: python tools/models/tflite_to_onnx.py IN.tflite OUT.onnx
(for the attention model also OUT.json: which mesh landmarks each refined output refines)
"""
import sys
import numpy as np
import onnx
from onnx import helper, numpy_helper, TensorProto
import tflite
from flatbuffers import flexbuffers

import custom_ops
from merge_branches import merge_twin_branches
from dense_heads import dense_heads_as_gemm

OPS = {v: k for k, v in tflite.BuiltinOperator.__dict__.items() if not k.startswith("_")}
DTYPES = {tflite.TensorType.FLOAT32: np.float32, tflite.TensorType.FLOAT16: np.float16, tflite.TensorType.INT32: np.int32, tflite.TensorType.INT64: np.int64}


def options(op, cls):
    o = cls()
    t = op.BuiltinOptions()
    o.Init(t.Bytes, t.Pos)
    return o


def same_pads(size, k, s, d=1):
    out = -(-size // s)
    total = max((out - 1) * s + (k - 1) * d + 1 - size, 0)
    return total // 2, total - total // 2


class Converter:
    def __init__(self, buf: bytes):
        self.m = tflite.Model.GetRootAsModel(buf, 0)
        self.g = self.m.Subgraphs(0)
        self.nodes, self.inits, self.consts = [], [], {}
        self.layout = {}  # tensor index -> 'nchw' | 'plain'
        self.nhwc_names = {}  # tensor index -> its NHWC copy
        self.counter = 0

    def tensor(self, i):
        return self.g.Tensors(i)

    def name(self, i):
        return f"t{i}_" + self.tensor(i).Name().decode().replace("/", "_").replace(":", "_")

    def shape(self, i):
        t = self.tensor(i)
        return [int(x) for x in t.ShapeAsNumpy()] if t.ShapeLength() else []

    def const(self, i):
        if i in self.consts:
            return self.consts[i]
        t = self.tensor(i)
        data = self.m.Buffers(t.Buffer()).DataAsNumpy()
        if isinstance(data, int) or data is None or len(data) == 0:
            return None
        arr = np.frombuffer(data.tobytes(), dtype=DTYPES[t.Type()]).reshape(self.shape(i))
        self.consts[i] = arr
        return arr

    def fresh(self, base):
        self.counter += 1
        return f"{base}_{self.counter}"

    def init(self, base, arr):
        n = self.fresh(base)
        self.inits.append(numpy_helper.from_array(np.ascontiguousarray(arr), n))
        return n

    def node(self, op, inputs, outputs, **attrs):
        self.nodes.append(helper.make_node(op, inputs, outputs, name=self.fresh(op), **attrs))

    def activation(self, out_name, fused):
        A = tflite.ActivationFunctionType
        if fused == A.NONE:
            return out_name, None
        tmp = self.fresh(out_name + "_pre")
        if fused == A.RELU:
            return tmp, ("Relu", [tmp], [out_name], {})
        if fused == A.RELU6:
            return tmp, ("Clip", [tmp, self.init("zero", np.array(0, np.float32)), self.init("six", np.array(6, np.float32))], [out_name], {})
        raise NotImplementedError(f"fused activation {fused}")

    def nhwc(self, i):
        """Name of tensor i in NHWC (transposing an NCHW tensor on the way, once per tensor; a
        1×1 map only needs its shape changed)."""
        if self.layout.get(i) != "nchw":
            return self.name(i)
        if i not in self.nhwc_names:
            out = self.fresh(self.name(i) + "_nhwc")
            shape = self.shape(i)
            if shape[1] == 1 and shape[2] == 1:
                self.node("Reshape", [self.name(i), self.init("shape", np.array(shape, np.int64))], [out])
            else:
                self.node("Transpose", [self.name(i)], [out], perm=[0, 2, 3, 1])
            self.nhwc_names[i] = out
        return self.nhwc_names[i]

    def convert(self, expose=()):
        """The ONNX model; `expose`: names of inner TFLite tensors to add as outputs (NHWC), for tests."""
        g = self.g
        inp = g.Inputs(0)
        shape = self.shape(inp)
        graph_in = helper.make_tensor_value_info("input", TensorProto.FLOAT, shape)
        if len(shape) == 4:
            self.node("Transpose", ["input"], [self.name(inp)], perm=[0, 3, 1, 2])
            self.layout[inp] = "nchw"
        else:  # a point list (the blendshape network's input): every tensor stays as TFLite lays it out
            self.node("Identity", ["input"], [self.name(inp)])
            self.layout[inp] = "plain"
        for k in range(g.OperatorsLength()):
            op = g.Operators(k)
            code = self.m.OperatorCodes(op.OpcodeIndex())
            kind = OPS[max(code.BuiltinCode(), code.DeprecatedBuiltinCode())]
            if kind == "CUSTOM":
                kind = "CUSTOM_" + code.CustomCode().decode()
            ins = [op.Inputs(j) for j in range(op.InputsLength())]
            outs = [op.Outputs(j) for j in range(op.OutputsLength())]
            getattr(self, "op_" + kind)(op, ins, outs)
        outputs = []
        for j in range(g.OutputsLength()):
            o = g.Outputs(j)
            name = self.tensor(o).Name().decode()
            self.node("Identity", [self.nhwc(o)], [name])
            outputs.append(helper.make_tensor_value_info(name, TensorProto.FLOAT, self.shape(o)))
        by_name = {self.tensor(i).Name().decode(): i for i in range(g.TensorsLength())}
        for name in expose:
            i = by_name[name]
            self.node("Identity", [self.nhwc(i)], [name])
            outputs.append(helper.make_tensor_value_info(name, TensorProto.FLOAT, self.shape(i)))
        graph = helper.make_graph(self.nodes, "mediapipe", [graph_in], outputs, self.inits)
        model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 16)], producer_name="blendface tflite_to_onnx")
        model.ir_version = 8
        onnx.checker.check_model(model)
        return model

    def conv_pads(self, i, kh, kw, o):
        """Explicit [top, left, bottom, right] pads; TF SAME puts the odd pixel at the end."""
        if o.Padding() != tflite.Padding.SAME:
            return [0, 0, 0, 0]
        _, h, wd, _ = self.shape(i)
        t, b = same_pads(h, kh, o.StrideH(), o.DilationHFactor())
        l, r = same_pads(wd, kw, o.StrideW(), o.DilationWFactor())
        return [t, l, b, r]

    # --- ops
    def op_DEQUANTIZE(self, op, ins, outs):
        self.consts[outs[0]] = self.const(ins[0]).astype(np.float32)

    def op_CONV_2D(self, op, ins, outs):
        o = options(op, tflite.Conv2DOptions)
        w = self.const(ins[1])  # O KH KW I
        b = self.const(ins[2]) if len(ins) > 2 and ins[2] >= 0 else np.zeros(w.shape[0], np.float32)
        kh, kw = w.shape[1], w.shape[2]
        if self.layout.get(ins[0]) == "plain":
            return self.pointwise_conv(op, o, ins, outs, w, b)
        pads = self.conv_pads(ins[0], kh, kw, o)
        out, act = self.activation(self.name(outs[0]), o.FusedActivationFunction())
        self.node("Conv", [self.name(ins[0]), self.init("w", w.transpose(0, 3, 1, 2).astype(np.float32)), self.init("b", b.astype(np.float32))], [out],
                  kernel_shape=[kh, kw], strides=[o.StrideH(), o.StrideW()], dilations=[o.DilationHFactor(), o.DilationWFactor()], pads=pads)
        if act:
            self.node(act[0], act[1], act[2], **act[3])
        self.layout[outs[0]] = "nchw"

    def pointwise_conv(self, op, o, ins, outs, w, b):
        """A 1×1 convolution on a tensor kept in TFLite's layout: a product over the last axis."""
        if w.shape[1:3] != (1, 1) or o.StrideH() != 1 or o.StrideW() != 1:
            raise NotImplementedError("only 1×1, stride-1 convolutions outside image layout")
        mm = self.fresh(self.name(outs[0]) + "_mm")
        self.node("MatMul", [self.name(ins[0]), self.init("w", w.reshape(w.shape[0], -1).T.astype(np.float32))], [mm])
        out, act = self.activation(self.name(outs[0]), o.FusedActivationFunction())
        self.node("Add", [mm, self.init("b", b.astype(np.float32))], [out])
        if act:
            self.node(act[0], act[1], act[2], **act[3])
        self.layout[outs[0]] = "plain"

    def op_DEPTHWISE_CONV_2D(self, op, ins, outs):
        o = options(op, tflite.DepthwiseConv2DOptions)
        w = self.const(ins[1])  # 1 KH KW C*M
        b = self.const(ins[2]) if len(ins) > 2 and ins[2] >= 0 else np.zeros(w.shape[3], np.float32)
        c = self.shape(ins[0])[3]
        kh, kw = w.shape[1], w.shape[2]
        pads = self.conv_pads(ins[0], kh, kw, o)
        out, act = self.activation(self.name(outs[0]), o.FusedActivationFunction())
        self.node("Conv", [self.name(ins[0]), self.init("dw", w.transpose(3, 0, 1, 2).astype(np.float32)), self.init("b", b.astype(np.float32))], [out],
                  kernel_shape=[kh, kw], strides=[o.StrideH(), o.StrideW()], dilations=[o.DilationHFactor(), o.DilationWFactor()], pads=pads, group=c)
        if act:
            self.node(act[0], act[1], act[2], **act[3])
        self.layout[outs[0]] = "nchw"

    def op_PRELU(self, op, ins, outs):
        alpha = self.const(ins[1]).astype(np.float32)
        c = alpha.shape[-1]
        self.node("PRelu", [self.name(ins[0]), self.init("alpha", alpha.reshape(-1)[-c:].reshape(c, 1, 1) if alpha.size == c else alpha.transpose(2, 0, 1))], [self.name(outs[0])])
        self.layout[outs[0]] = "nchw"

    def op_RELU(self, op, ins, outs):
        self.node("Relu", [self.name(ins[0])], [self.name(outs[0])])
        self.layout[outs[0]] = self.layout.get(ins[0], "nchw")

    def elementwise(self, onnx_op, opts_cls, op, ins, outs, default_layout, into=None):
        """ADD / MUL / SUB / DIV: constant operands become initialisers (NCHW beside an NCHW tensor),
        fused activation after; `into`: write the result under this name instead of the output's."""
        o = options(op, opts_cls) if opts_cls else None
        computed = [i for i in ins if i in self.layout]
        nchw = any(self.layout[i] == "nchw" for i in computed)
        names = []
        for i in ins:
            c = self.const(i) if i not in self.layout else None
            if c is not None:
                c = c.astype(np.float32)
                names.append(self.init(onnx_op.lower() + "c", c.transpose(0, 3, 1, 2) if c.ndim == 4 and nchw else c))
            elif nchw and self.layout.get(i) != "nchw" and len(self.shape(i)) == 4:
                raise NotImplementedError(f"{onnx_op} of an NCHW and a plain 4-D tensor")
            else:
                names.append(self.name(i))
        out, act = self.activation(into or self.name(outs[0]), o.FusedActivationFunction() if o else tflite.ActivationFunctionType.NONE)
        self.node(onnx_op, names, [out])
        if act:
            self.node(act[0], act[1], act[2], **act[3])
        self.layout[outs[0]] = "nchw" if nchw else ("plain" if computed else default_layout)

    def op_ADD(self, op, ins, outs):
        self.elementwise("Add", tflite.AddOptions, op, ins, outs, "nchw")

    def op_MUL(self, op, ins, outs):
        self.elementwise("Mul", tflite.MulOptions, op, ins, outs, "plain")

    def op_SUB(self, op, ins, outs):
        self.elementwise("Sub", tflite.SubOptions, op, ins, outs, "plain")

    def op_DIV(self, op, ins, outs):
        self.elementwise("Div", tflite.DivOptions, op, ins, outs, "plain")

    def op_SQUARED_DIFFERENCE(self, op, ins, outs):
        diff = self.fresh(self.name(outs[0]) + "_diff")
        self.elementwise("Sub", None, op, ins, outs, "plain", into=diff)
        self.node("Mul", [diff, diff], [self.name(outs[0])])

    def unary(self, onnx_op, ins, outs):
        self.node(onnx_op, [self.name(ins[0])], [self.name(outs[0])])
        self.layout[outs[0]] = self.layout.get(ins[0], "plain")

    def op_LOGISTIC(self, op, ins, outs):
        self.unary("Sigmoid", ins, outs)

    def op_NEG(self, op, ins, outs):
        self.unary("Neg", ins, outs)

    def op_SQRT(self, op, ins, outs):
        self.unary("Sqrt", ins, outs)

    def op_RSQRT(self, op, ins, outs):
        root = self.fresh(self.name(outs[0]) + "_sqrt")
        self.node("Sqrt", [self.name(ins[0])], [root])
        self.node("Reciprocal", [root], [self.name(outs[0])])
        self.layout[outs[0]] = self.layout.get(ins[0], "plain")

    def plain_input(self, i, what):
        if self.layout.get(i) == "nchw":
            raise NotImplementedError(f"{what} of an image-layout tensor")
        return self.name(i)

    def reduce(self, onnx_op, op, ins, outs):
        o = options(op, tflite.ReducerOptions)
        rank = len(self.shape(ins[0]))
        axes = [int(a) % rank for a in np.atleast_1d(self.const(ins[1]))]
        x = self.plain_input(ins[0], onnx_op)
        if onnx_op == "ReduceSum":  # axes are an input from opset 13
            self.node(onnx_op, [x, self.init("axes", np.array(axes, np.int64))], [self.name(outs[0])], keepdims=int(o.KeepDims()))
        else:
            self.node(onnx_op, [x], [self.name(outs[0])], axes=axes, keepdims=int(o.KeepDims()))
        self.layout[outs[0]] = "plain"

    def op_MEAN(self, op, ins, outs):
        self.reduce("ReduceMean", op, ins, outs)

    def op_SUM(self, op, ins, outs):
        self.reduce("ReduceSum", op, ins, outs)

    def op_TRANSPOSE(self, op, ins, outs):
        perm = [int(a) for a in self.const(ins[1])]
        self.node("Transpose", [self.plain_input(ins[0], "TRANSPOSE")], [self.name(outs[0])], perm=perm)
        self.layout[outs[0]] = "plain"

    def op_MAX_POOL_2D(self, op, ins, outs):
        o = options(op, tflite.Pool2DOptions)
        _, h, wd, _ = self.shape(ins[0])
        kh, kw = o.FilterHeight(), o.FilterWidth()
        pads = [0, 0, 0, 0]
        if o.Padding() == tflite.Padding.SAME:
            t, b = same_pads(h, kh, o.StrideH())
            l, r = same_pads(wd, kw, o.StrideW())
            pads = [t, l, b, r]
        self.node("MaxPool", [self.name(ins[0])], [self.name(outs[0])], kernel_shape=[kh, kw], strides=[o.StrideH(), o.StrideW()], pads=pads)
        self.layout[outs[0]] = "nchw"

    def op_PAD(self, op, ins, outs):
        p = self.const(ins[1]).astype(np.int64)  # NHWC [[n0,n1],[h0,h1],[w0,w1],[c0,c1]]
        order = [0, 3, 1, 2]
        pads = [int(p[a][0]) for a in order] + [int(p[a][1]) for a in order]
        self.node("Pad", [self.name(ins[0]), self.init("pads", np.array(pads, np.int64))], [self.name(outs[0])], mode="constant")
        self.layout[outs[0]] = "nchw"

    def op_RESHAPE(self, op, ins, outs):
        shape = np.array(self.shape(outs[0]), np.int64)
        self.node("Reshape", [self.nhwc(ins[0]), self.init("shape", shape)], [self.name(outs[0])])
        self.layout[outs[0]] = "plain"

    def op_STRIDED_SLICE(self, op, ins, outs):
        begin, end, strides = (self.const(i) for i in ins[1:4])
        shape = self.shape(ins[0])
        o = options(op, tflite.StridedSliceOptions)
        if o.EllipsisMask() or o.NewAxisMask():
            raise NotImplementedError("STRIDED_SLICE with ellipsis or new axes")
        # masked ends run to the axis' end; a shrunk axis is one index wide, then dropped
        lo = [0 if o.BeginMask() >> a & 1 else int(begin[a]) for a in range(len(shape))]
        hi = [shape[a] if o.EndMask() >> a & 1 else (lo[a] + 1 if o.ShrinkAxisMask() >> a & 1 else int(end[a])) for a in range(len(shape))]
        x = self.nhwc(ins[0])
        if lo == [0] * len(shape) and hi == shape and np.all(strides == 1):
            if self.shape(outs[0]) == shape:
                self.node("Identity", [x], [self.name(outs[0])])
            else:
                self.node("Reshape", [x, self.init("shape", np.array(self.shape(outs[0]), np.int64))], [self.name(outs[0])])
        else:
            sliced = self.fresh(self.name(outs[0]) + "_slice")
            self.node("Slice", [x, self.init("starts", np.array(lo, np.int64)), self.init("ends", np.array(hi, np.int64)),
                                self.init("axes", np.arange(len(shape), dtype=np.int64)), self.init("steps", np.array(strides, np.int64))], [sliced])
            self.node("Reshape", [sliced, self.init("shape", np.array(self.shape(outs[0]), np.int64))], [self.name(outs[0])])
        self.layout[outs[0]] = "plain"

    def custom_options(self, op):
        return flexbuffers.Loads(bytes(op.CustomOptionsAsNumpy())) if op.CustomOptionsLength() else {}

    def op_CUSTOM_Landmarks2TransformMatrix(self, op, ins, outs):
        custom_ops.landmarks_to_transform_matrix(self, self.name(ins[0]), self.name(outs[0]), self.custom_options(op))
        self.layout[outs[0]] = "plain"

    def op_CUSTOM_TransformTensorBilinear(self, op, ins, outs):
        _, h, w, _ = self.shape(ins[0])
        custom_ops.transform_tensor_bilinear(self, self.name(ins[0]), self.name(ins[1]), self.name(outs[0]), h, w, self.custom_options(op))
        self.layout[outs[0]] = "nchw"

    def op_CUSTOM_TransformLandmarks(self, op, ins, outs):
        custom_ops.transform_landmarks(self, self.name(ins[0]), self.name(ins[1]), self.name(outs[0]))
        self.layout[outs[0]] = "plain"

    def op_CONCATENATION(self, op, ins, outs):
        o = options(op, tflite.ConcatenationOptions)
        axis = o.Axis()
        def operand(i):
            c = self.const(i) if i not in self.layout else None
            return self.init("concat", c.astype(np.float32)) if c is not None else self.nhwc(i)
        names = [operand(i) for i in ins]
        self.node("Concat", names, [self.name(outs[0])], axis=axis)
        self.layout[outs[0]] = "plain"


def refinements(tflite_bytes: bytes) -> dict:
    """For each refined output of the attention model (lips, eyes, irises): the mesh landmarks its
    points refine, in order (from the crop op that feeds it), or for an iris (new points) the
    contour of the eye around it."""
    m = tflite.Model.GetRootAsModel(tflite_bytes, 0)
    g = m.Subgraphs(0)
    producer, consumer, ops = {}, {}, []
    for k in range(g.OperatorsLength()):
        op = g.Operators(k)
        code = m.OperatorCodes(op.OpcodeIndex())
        kind = code.CustomCode().decode() if code.CustomCode() else OPS[max(code.BuiltinCode(), code.DeprecatedBuiltinCode())]
        ops.append((kind, op))
        for j in range(op.OutputsLength()):
            producer[op.Outputs(j)] = (kind, op)
        for j in range(op.InputsLength()):
            consumer.setdefault(op.Inputs(j), []).append((kind, op))
    out = {}
    for kind, op in ops:
        if kind != "TransformLandmarks":
            continue
        mkind, mop = producer[op.Inputs(1)]  # MUL(matrix, scale)
        _, l2tm = producer[mop.Inputs(0)] if mkind == "MUL" else (mkind, mop)
        subset = flexbuffers.Loads(bytes(l2tm.CustomOptionsAsNumpy()))["subset_idxs"]
        _, reshape = consumer[op.Outputs(0)][0]
        name = g.Tensors(reshape.Outputs(0)).Name().decode()
        n = int(g.Tensors(op.Inputs(0)).ShapeAsNumpy()[1])
        out[name] = {"points": n, "refines": subset if len(subset) == n else None, "eye": subset[:16] if len(subset) != n else None}
    return out


def convert(tflite_bytes: bytes, expose=(), merge=True) -> onnx.ModelProto:
    """The ONNX model; `merge` (default on): twin heads run as one (see merge_branches.py); dense
    heads run as Gemm (see dense_heads.py)."""
    model = Converter(tflite_bytes).convert(expose)
    return dense_heads_as_gemm(merge_twin_branches(model) if merge else model)


if __name__ == "__main__":
    src, dst = sys.argv[1], sys.argv[2]
    buf = open(src, "rb").read()
    model = convert(buf)
    onnx.save(model, dst)
    meta = refinements(buf)
    if meta:
        import json
        with open(dst.replace(".onnx", ".json"), "w") as f:
            json.dump({"refinements": meta}, f)
    print(f"[models] {src} -> {dst}: {len(model.graph.node)} nodes")
