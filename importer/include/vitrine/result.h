#pragma once
// Result<T>: the value of a library call, or a message saying what went wrong and where.
// Every module boundary (importer, pipeline stage, renderer init) returns one; no exception
// crosses a boundary. (std::expected is C++23; g++ 12 does not have it.)
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace vitrine {

struct Error {
    std::string message; // names the file and the problem, e.g. "bunny.glb: accessor 3: ..."
};

template <typename T> class [[nodiscard]] Result {
public:
    Result(T value) : m_v(std::move(value)) {}
    Result(Error error) : m_v(std::move(error)) {}

    bool ok() const { return m_v.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<0>(m_v); }
    const T& value() const& { return std::get<0>(m_v); }
    T&& value() && { return std::get<0>(std::move(m_v)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const { return std::get<1>(m_v); }
    const std::string& message() const { return error().message; }

private:
    std::variant<T, Error> m_v;
};

// Result<void>: success, or an error.
template <> class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : m_error(std::move(error)) {}
    bool ok() const { return !m_error; }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return *m_error; }
    const std::string& message() const { return m_error->message; }

private:
    std::optional<Error> m_error;
};

inline Error makeError(std::string message) { return Error{std::move(message)}; }

} // namespace vitrine
