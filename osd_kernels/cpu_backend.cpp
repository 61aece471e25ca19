#include "cpu_backend.h"

#include <algorithm>
#include <string>

#include "../far/error.h"

namespace hnuss::osd {

template <class Real>
CpuBuffer<Real>::CpuBuffer(std::shared_ptr<CpuDevice>, int64_t count) {
    if (count < 0) throw far::Error("CpuBuffer: negative size " + std::to_string(count));
    data_.assign(static_cast<size_t>(count), Real(0));
}

template <class Real>
void CpuBuffer<Real>::write(const Real* host, int64_t count, int64_t at) {
    if (count < 0 || at < 0 || at > this->count() || count > this->count() - at)
        throw far::Error("CpuBuffer::write: " + std::to_string(count) + " elements at " + std::to_string(at) +
                         " do not fit a buffer of " + std::to_string(this->count()));
    std::copy(host, host + count, data_.begin() + at);
}

template <class Real>
void CpuBuffer<Real>::read(Real* host, int64_t count, int64_t at) const {
    if (count < 0 || at < 0 || at > this->count() || count > this->count() - at)
        throw far::Error("CpuBuffer::read: " + std::to_string(count) + " elements at " + std::to_string(at) +
                         " do not fit a buffer of " + std::to_string(this->count()));
    std::copy(data_.begin() + at, data_.begin() + at + count, host);
}

template class CpuBuffer<float>;
template class CpuBuffer<double>;

}  // namespace hnuss::osd
