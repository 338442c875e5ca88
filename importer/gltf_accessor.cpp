#include "gltf_accessor.h"

#include "vitrine/checked.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vitrine::gltf {
namespace {

int componentSize(int type) {
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

int typeComponents(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
    }
}

// One component as float, per glTF 2.0 §3.11 "Animations"/"Accessor normalization" (the same table).
float decode(const unsigned char* p, int type, bool normalized) {
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0f : float(p[0]);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const auto v = std::int8_t(p[0]);
        return normalized ? std::max(v / 127.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        std::int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return float(v);
    }
    }
    return 0.0f;
}

// A validated view of `count` elements of `elementSize` bytes, `stride` apart.
struct View {
    const unsigned char* data = nullptr;
    size_t stride = 0;
};

Result<View> locate(const tinygltf::Model& model, int bufferView, size_t byteOffset, size_t count,
                    size_t elementSize, bool allowStride, const std::string& what) {
    if (bufferView < 0 || size_t(bufferView) >= model.bufferViews.size())
        return makeError(what + ": bufferView " + std::to_string(bufferView) + " does not exist");
    const auto& bv = model.bufferViews[bufferView];
    if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size())
        return makeError(what + ": bufferView " + std::to_string(bufferView) + " refers to missing buffer " +
                         std::to_string(bv.buffer));
    const auto& buf = model.buffers[bv.buffer];
    if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
        return makeError(what + ": bufferView " + std::to_string(bufferView) + " (offset " + std::to_string(bv.byteOffset) +
                         ", length " + std::to_string(bv.byteLength) + ") runs past the end of buffer " +
                         std::to_string(bv.buffer) + " (" + std::to_string(buf.data.size()) + " bytes)");
    size_t stride = elementSize;
    if (allowStride && bv.byteStride != 0) {
        if (bv.byteStride < elementSize || bv.byteStride > 252 || bv.byteStride % 4 != 0)
            return makeError(what + ": bufferView " + std::to_string(bufferView) + " has byteStride " +
                             std::to_string(bv.byteStride) + " (must be a multiple of 4, >= element size " +
                             std::to_string(elementSize) + ", <= 252)");
        stride = bv.byteStride;
    }
    if (count == 0) return View{buf.data.data() + bv.byteOffset, stride};
    // Overflow-safe check of byteOffset + stride * (count - 1) + elementSize <= byteLength.
    const size_t len = bv.byteLength;
    if (byteOffset > len || elementSize > len - byteOffset || (count - 1) > (len - byteOffset - elementSize) / stride)
        return makeError(what + ": " + std::to_string(count) + " elements of " + std::to_string(elementSize) +
                         " bytes at offset " + std::to_string(byteOffset) + " (stride " + std::to_string(stride) +
                         ") do not fit in bufferView " + std::to_string(bufferView) + " (" + std::to_string(len) + " bytes)");
    return View{buf.data.data() + bv.byteOffset + byteOffset, stride};
}

Result<const tinygltf::Accessor*> accessorAt(const tinygltf::Model& model, int index, size_t maxCount,
                                             const std::string& what) {
    if (index < 0 || size_t(index) >= model.accessors.size())
        return makeError(what + ": accessor " + std::to_string(index) + " does not exist");
    const auto& a = model.accessors[index];
    if (a.count > maxCount)
        return makeError(what + ": accessor " + std::to_string(index) + " has " + std::to_string(a.count) +
                         " elements, over the limit of " + std::to_string(maxCount));
    if (componentSize(a.componentType) == 0)
        return makeError(what + ": accessor " + std::to_string(index) + " has invalid componentType " +
                         std::to_string(a.componentType));
    return &a;
}

// Charges `elements` x `bytesEach` output bytes (and, without a bufferView, `elements` zero-filled
// elements) before anything is allocated.
Result<void> charge(DecodeBudget& budget, size_t elements, size_t bytesEach, bool zeroFilled, const std::string& name) {
    if (zeroFilled && elements > budget.maxZeroFilled - std::min(budget.zeroFilled, budget.maxZeroFilled))
        return makeError(name + ": has no bufferView (" + std::to_string(elements) +
                         " zero elements from no data); accessors without a bufferView may hold " +
                         std::to_string(budget.maxZeroFilled) + " elements in all");
    size_t bytes = 0, total = 0;
    if (!checkedMul(elements, bytesEach, bytes) || !checkedAdd(budget.bytes, bytes, total) || total > budget.maxBytes)
        return makeError(name + ": decoding its " + std::to_string(elements) + " elements would bring the accessors' decoded data to " +
                         (total ? std::to_string(total) : std::string("more than 2^64")) + " bytes, over the limit of " +
                         std::to_string(budget.maxBytes) + " bytes (" + budget.rule + ")");
    if (zeroFilled) budget.zeroFilled += elements;
    budget.bytes = total;
    return {};
}

std::uint32_t decodeIndex(const unsigned char* p, int type) {
    if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return p[0];
    if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
    }
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

} // namespace

Result<std::vector<float>> readFloats(const tinygltf::Model& model, int index, int components,
                                      std::initializer_list<int> allowed, size_t maxCount, DecodeBudget& budget,
                                      const std::string& what) {
    auto acc = accessorAt(model, index, maxCount, what);
    if (!acc) return acc.error();
    const tinygltf::Accessor& a = **acc;
    const std::string name = what + ": accessor " + std::to_string(index);
    if (typeComponents(a.type) != components)
        return makeError(name + " has " + std::to_string(typeComponents(a.type)) + " components per element, expected " +
                         std::to_string(components));
    bool ok = false;
    for (int t : allowed) ok |= t == a.componentType;
    if (!ok) return makeError(name + " has componentType " + std::to_string(a.componentType) + ", not allowed here");
    const bool needsNormalized = a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (needsNormalized && !a.normalized && components != 1)
        return makeError(name + ": integer attribute must be normalized here");
    const size_t cs = componentSize(a.componentType), elem = cs * components;

    // Every source is located (its elements must lie in the buffer) and the output charged to the file's
    // budget before the output is allocated: the file's bytes, not its claims, bound what is allocated.
    Result<View> view = View{};
    if (a.bufferView >= 0) {
        view = locate(model, a.bufferView, a.byteOffset, a.count, elem, true, name);
        if (!view) return view.error();
    }
    if (auto ok = charge(budget, a.count, sizeof(float) * size_t(components), a.bufferView < 0, name); !ok) return ok.error();
    std::vector<float> out(a.count * components, 0.0f);
    if (a.bufferView >= 0) { // without a bufferView the base values are zeros (§3.6.2.3)
        for (size_t i = 0; i < a.count; ++i)
            for (int c = 0; c < components; ++c)
                out[i * components + c] = decode(view->data + i * view->stride + c * cs, a.componentType, a.normalized);
    }
    if (a.sparse.isSparse) {
        const auto& sp = a.sparse;
        if (sp.count <= 0 || size_t(sp.count) > a.count)
            return makeError(name + ": sparse count " + std::to_string(sp.count) + " is out of range");
        const int ics = componentSize(sp.indices.componentType);
        if (ics == 0 || sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
            sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT || sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
            return makeError(name + ": sparse indices have an invalid componentType");
        auto iv = locate(model, sp.indices.bufferView, size_t(std::max(0, sp.indices.byteOffset)), size_t(sp.count), size_t(ics), false, name + " sparse indices");
        if (!iv) return iv.error();
        auto vv = locate(model, sp.values.bufferView, size_t(std::max(0, sp.values.byteOffset)), size_t(sp.count), elem, false, name + " sparse values");
        if (!vv) return vv.error();
        for (int k = 0; k < sp.count; ++k) {
            // As an integer: a float holds indices exactly only up to 2^24.
            const size_t target = decodeIndex(iv->data + size_t(k) * ics, sp.indices.componentType);
            if (target >= a.count)
                return makeError(name + ": sparse index " + std::to_string(target) + " is beyond count " + std::to_string(a.count));
            for (int c = 0; c < components; ++c)
                out[target * components + c] = decode(vv->data + size_t(k) * elem + c * cs, a.componentType, a.normalized);
        }
    }
    for (float v : out)
        if (!std::isfinite(v)) return makeError(name + " contains NaN or infinite values");
    return out;
}

Result<std::vector<std::uint32_t>> readIndices(const tinygltf::Model& model, int index, size_t maxCount,
                                               DecodeBudget& budget, const std::string& what) {
    auto acc = accessorAt(model, index, maxCount, what);
    if (!acc) return acc.error();
    const tinygltf::Accessor& a = **acc;
    const std::string name = what + ": index accessor " + std::to_string(index);
    if (a.type != TINYGLTF_TYPE_SCALAR) return makeError(name + " is not SCALAR");
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        return makeError(name + " must be unsigned byte, short or int");
    if (a.sparse.isSparse) return makeError(name + " is sparse, which glTF does not allow for indices");
    const size_t cs = componentSize(a.componentType);
    auto view = locate(model, a.bufferView, a.byteOffset, a.count, cs, false, name);
    if (!view) return view.error();
    if (auto ok = charge(budget, a.count, sizeof(std::uint32_t), false, name); !ok) return ok.error();
    std::vector<std::uint32_t> out(a.count);
    for (size_t i = 0; i < a.count; ++i) out[i] = decodeIndex(view->data + i * cs, a.componentType);
    return out;
}

} // namespace vitrine::gltf
