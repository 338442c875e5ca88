#pragma once
// The decimator's vertex -> face incidence (pipeline/derive/decimate.cpp; private): one flat pool
// instead of a vector per vertex. Each vertex owns a run [begin, begin + cap) of the pool, the first
// `count` entries used. A collapse rewrites the survivor's list: in place when it fits, else in the
// removed vertex's run when that one is big enough, else in a new run at the pool's end (the old run
// becomes garbage). When the pool holds more than twice the live entries it is compacted in one pass.
// Spans returned by faces() stay valid until the next assign(). Each vertex's collapse stamp (the
// queue's staleness test, decimate_heap.h) is kept beside its run: the test and the face-list look-up
// that follows it then read one cache line.
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "decimate_memory.h"

namespace vitrine::pipeline::derive::detail {

class VertexFaces {
public:
    // Precondition: every index of `faces` is below nv.
    template <class Faces> void build(const Faces& faces, size_t nv) {
        m_runs.assign(nv, Run{});
        for (const auto& t : faces)
            for (auto i : t) ++m_runs[i].count;
        std::uint32_t offset = 0;
        for (Run& r : m_runs) r.begin = offset, r.cap = r.count, offset += r.count, r.count = 0;
        m_pool.reserve(2 * size_t(offset) + kSlack), m_pool.resize(offset); // the most before a compaction
        for (std::uint32_t f = 0; f < faces.size(); ++f)
            for (auto i : faces[f]) {
                Run& r = m_runs[i];
                m_pool[r.begin + r.count++] = f;
            }
        m_used = offset;
    }
    std::span<const std::uint32_t> faces(std::uint32_t v) const { return {m_pool.data() + m_runs[v].begin, m_runs[v].count}; }
    // Starts fetching v's run (its stamp and where its list lies).
    void prefetch(std::uint32_t v) const { __builtin_prefetch(&m_runs[v]); }
    std::uint32_t count(std::uint32_t v) const { return m_runs[v].count; }
    bool empty(std::uint32_t v) const { return m_runs[v].count == 0; }
    std::uint32_t stamp(std::uint32_t v) const { return m_runs[v].stamp; }
    void bumpStamp(std::uint32_t v) { ++m_runs[v].stamp; }
    // Removes face f from v's list, keeping the order of the others.
    void remove(std::uint32_t v, std::uint32_t f) {
        Run& r = m_runs[v];
        std::uint32_t* p = m_pool.data() + r.begin;
        std::uint32_t n = 0;
        for (std::uint32_t k = 0; k < r.count; ++k)
            if (p[k] != f) p[n++] = p[k];
        m_used -= r.count - n;
        r.count = n;
    }
    // Replaces u's list by `list` (which must not alias the pool) and empties `donor`'s, whose run u may
    // take over.
    void assign(std::uint32_t u, std::span<const std::uint32_t> list, std::uint32_t donor) {
        const auto n = std::uint32_t(list.size());
        m_used -= m_runs[u].count + m_runs[donor].count;
        m_runs[donor].count = 0;
        if (n > m_runs[u].cap) {
            if (n <= m_runs[donor].cap) {
                std::swap(m_runs[u].begin, m_runs[donor].begin);
                std::swap(m_runs[u].cap, m_runs[donor].cap);
            } else {
                if (m_pool.size() + n + 4 > 2 * size_t(m_used) + kSlack) compact();
                m_runs[u].begin = std::uint32_t(m_pool.size()), m_runs[u].cap = n + 4;
                m_pool.resize(m_pool.size() + n + 4);
            }
        }
        std::uint32_t* p = m_pool.data() + m_runs[u].begin;
        for (std::uint32_t k = 0; k < n; ++k) p[k] = list[k];
        m_runs[u].count = n;
        m_used += n;
    }

private:
    static constexpr size_t kSlack = 4096;
    struct Run {
        std::uint32_t begin = 0, count = 0, cap = 0, stamp = 0;
    };
    // Rewrites the pool in vertex order with every run trimmed to its count.
    void compact() {
        BigVector<std::uint32_t> pool;
        pool.reserve(2 * size_t(m_used) + kSlack);
        for (Run& r : m_runs) {
            const auto begin = std::uint32_t(pool.size());
            pool.insert(pool.end(), m_pool.begin() + r.begin, m_pool.begin() + r.begin + r.count);
            r.begin = begin, r.cap = r.count;
        }
        m_pool.swap(pool);
    }
    BigVector<Run> m_runs;
    BigVector<std::uint32_t> m_pool;
    std::uint32_t m_used = 0; // entries in use (the sum of the counts)
};

} // namespace vitrine::pipeline::derive::detail
