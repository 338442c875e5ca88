#pragma once
// The decimator's queue of candidate edge collapses (pipeline/derive/decimate.cpp; private).
// Lazy invalidation: a candidate records the collapse stamps of its two ends when queued; the caller
// skips a popped candidate whose stamps no longer match (stale) and may purge stale ones in bulk.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "decimate_memory.h"

namespace vitrine::pipeline::derive::detail {

struct Candidate {
    std::uint32_t u, v; // u survives at `p`, v goes
    std::uint32_t stampU, stampV;
};

// A 4-ary min-heap of candidates with lazy invalidation (a popped candidate whose end stamps no longer
// match is stale and skipped). The heap holds 8-byte keys, the cost's float bits (non-negative floats
// order as their bit patterns) above a slot in a candidate pool, so four children share a cache line
// and comparisons are integer ones; equal costs pop in slot order. Pool slots are reused.
// Precondition: costs are >= 0 and not NaN (quadric errors are clamped at 0).
class CandidateHeap {
public:
    // Room for what may queue up from n initial candidates: the caller purges at 4 per live face,
    // about 2.7 per edge; with that reserved the arrays are not reallocated and copied into fresh
    // memory on the way.
    static size_t reserveFor(size_t n) { return 3 * n; }
    // Takes `pool` as the initial candidates, candidate i costing costs[i] (slot i).
    void assign(BigVector<Candidate>&& pool, const BigVector<float>& costs) {
        m_pool = std::move(pool), m_free.clear(), m_h.clear();
        m_pool.reserve(reserveFor(m_pool.size())), m_h.reserve(reserveFor(m_pool.size()));
        for (size_t i = 0; i < m_pool.size(); ++i) m_h.push_back(key(costs[i], std::uint32_t(i)));
        if (m_h.size() > 1)
            for (size_t i = (m_h.size() - 2) / 4 + 1; i-- > 0;) down(i);
    }
    bool empty() const { return m_h.empty(); }
    size_t size() const { return m_h.size(); }
    // Drops every queued candidate for which stale(candidate) holds and re-heapifies (O(n)): cheaper
    // than popping them one by one through the heap's depth. The keys' candidates lie at random in the
    // pool, and what stale() reads about them at random too: the pass runs ahead, fetching the
    // candidate kAhead keys on and calling fetch(candidate) (which may prefetch what stale() will
    // read) kAhead / 2 keys on.
    template <class Stale, class Fetch> void compact(const Stale& stale, const Fetch& fetch) {
        constexpr size_t kAhead = 16;
        const size_t total = m_h.size();
        size_t n = 0;
        for (size_t i = 0; i < total; ++i) {
            if (i + kAhead < total) __builtin_prefetch(&m_pool[std::uint32_t(m_h[i + kAhead])]);
            if (i + kAhead / 2 < total) fetch(m_pool[std::uint32_t(m_h[i + kAhead / 2])]);
            const std::uint64_t k = m_h[i];
            if (stale(m_pool[std::uint32_t(k)])) m_free.push_back(std::uint32_t(k));
            else m_h[n++] = k;
        }
        m_h.resize(n);
        if (m_h.size() > 1)
            for (size_t i = (m_h.size() - 2) / 4 + 1; i-- > 0;) down(i);
    }
    void push(float cost, const Candidate& c) {
        std::uint32_t slot;
        if (!m_free.empty()) slot = m_free.back(), m_free.pop_back(), m_pool[slot] = c;
        else slot = std::uint32_t(m_pool.size()), m_pool.push_back(c);
        const std::uint64_t k = key(cost, slot);
        m_h.push_back(k);
        size_t i = m_h.size() - 1;
        while (i > 0) {
            const size_t p = (i - 1) / 4;
            if (!(k < m_h[p])) break;
            m_h[i] = m_h[p], i = p;
        }
        m_h[i] = k;
    }
    // The candidate that pop() returns next. Precondition: !empty().
    const Candidate& top() const { return m_pool[std::uint32_t(m_h.front())]; }
    // Starts fetching the candidate that pop() returns next (the queue's order is random in memory).
    void prefetchTop() const {
        if (!m_h.empty()) __builtin_prefetch(&m_pool[std::uint32_t(m_h.front())]);
    }
    Candidate pop() {
        const std::uint32_t slot = std::uint32_t(m_h.front());
        m_h.front() = m_h.back();
        m_h.pop_back();
        if (!m_h.empty()) down(0);
        m_free.push_back(slot);
        return m_pool[slot];
    }

private:
    static std::uint64_t key(float cost, std::uint32_t slot) {
        std::uint32_t bits;
        std::memcpy(&bits, &cost, 4);
        return (std::uint64_t(bits) << 32) | slot;
    }
    void down(size_t i) {
        const std::uint64_t k = m_h[i];
        const size_t n = m_h.size();
        for (;;) {
            const size_t first = 4 * i + 1;
            if (first >= n) break;
            size_t best = first;
            const size_t last = std::min(first + 4, n);
            for (size_t c = first + 1; c < last; ++c)
                if (m_h[c] < m_h[best]) best = c;
            if (!(m_h[best] < k)) break;
            m_h[i] = m_h[best], i = best;
        }
        m_h[i] = k;
    }
    BigVector<std::uint64_t> m_h;
    BigVector<Candidate> m_pool;
    BigVector<std::uint32_t> m_free;
};

} // namespace vitrine::pipeline::derive::detail
