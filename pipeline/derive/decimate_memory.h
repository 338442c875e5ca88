#pragma once
// Memory for the decimator's big arrays (pipeline/derive/decimate.cpp; private). The queue visits the
// surface in cost order, i.e. at random, so nearly every step touches cold memory: with 4 KiB pages
// that is also a TLB miss (costly, twice so under virtualisation) and, on first touch, a page fault.
// Blocks of 2 MiB and more are aligned to 2 MiB and advised as transparent huge pages (Linux; elsewhere,
// or when the kernel declines, they are ordinary memory).
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vitrine::pipeline::derive::detail {

template <class T> struct HugePageAllocator {
    using value_type = T;
    static constexpr std::size_t kHuge = std::size_t(2) << 20, kMin = std::size_t(2) << 20;
    HugePageAllocator() = default;
    template <class U> HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < kMin) return std::allocator<T>().allocate(n);
        const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        void* p = std::aligned_alloc(kHuge, rounded);
        if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        madvise(p, rounded, MADV_HUGEPAGE); // advice only: failure leaves ordinary pages
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (n * sizeof(T) < kMin) std::allocator<T>().deallocate(p, n);
        else std::free(p);
    }
    template <class U> bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

template <class T> using BigVector = std::vector<T, HugePageAllocator<T>>;

} // namespace vitrine::pipeline::derive::detail
