#pragma once
// Between numpy arrays and the library's std::vectors: outputs hand the vector itself to numpy
// (a capsule owns it, no copy); inputs are read from C-contiguous arrays of the exact dtype (the
// Python layer, hnuss/__init__.py, converts with numpy first).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "far/error.h"

namespace hnuss::python {

namespace nb = nanobind;

template <class T>
using Array = nb::ndarray<nb::numpy, T>;
template <class T>
using Input = nb::ndarray<const T, nb::c_contig, nb::device::cpu>;

// Moves `v` into a numpy array of the given shape (whose product must be v.size()).
template <class T>
Array<T> toNumpy(std::vector<T>&& v, std::initializer_list<size_t> shape) {
    size_t total = 1;
    for (size_t s : shape) total *= s;
    if (total != v.size()) throw far::Error("internal: array of " + std::to_string(v.size()) + " values for its shape");
    auto* owned = new std::vector<T>(std::move(v));
    nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
    return Array<T>(owned->data(), shape.size(), shape.begin(), owner);
}

// The values of a 1D (or any, flattened) input array, copied.
template <class T>
std::vector<T> toVector(const Input<T>& a) {
    return std::vector<T>(a.data(), a.data() + a.size());
}

}  // namespace hnuss::python
