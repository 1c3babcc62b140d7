// abcd: the rows of an options table (Options::for_each_option,
// VolumeOptions::for_each_option): each field of an options struct once,
// with its name, its accepted values and a line of help, from which the
// library's validate(), collide's command line, --json and batch lines and
// the Python keywords are all made.
#pragma once

#include <optional>
#include <span>
#include <type_traits>

#include <glm/vec3.hpp>

namespace abcd {

/// The kinds of field an options table holds; every front end reads and
/// writes each kind in one way (a new kind is a case in each of them).
enum class OptionKind {
    Whole,        ///< int, within the row's range
    Number,       ///< double, within the row's range
    MaybeNumber,  ///< std::optional<double>: unset (null, None), or within the row's range
    Flag,         ///< bool
    Word,         ///< an enum, spelled by the row's words
    MaybePoint,   ///< std::optional<glm::dvec3>: unset, or three finite numbers
};

/// The kind of a field of type T; a type outside OptionKind does not compile.
template <class T>
constexpr OptionKind option_kind()
{
    if constexpr (std::is_same_v<T, int>)
        return OptionKind::Whole;
    else if constexpr (std::is_same_v<T, double>)
        return OptionKind::Number;
    else if constexpr (std::is_same_v<T, std::optional<double>>)
        return OptionKind::MaybeNumber;
    else if constexpr (std::is_same_v<T, bool>)
        return OptionKind::Flag;
    else if constexpr (std::is_enum_v<T>)
        return OptionKind::Word;
    else if constexpr (std::is_same_v<T, std::optional<glm::dvec3>>)
        return OptionKind::MaybePoint;
    else
        static_assert(!sizeof(T), "an options table holds int, double, bool, enum and optional double or point fields");
}

/// The values a Whole, Number or MaybeNumber option accepts: from lo to hi,
/// or above lo and at most hi.
struct OptionRange {
    double lo = 0.0;
    double hi = 0.0;
    bool above = false;           ///< lo itself is refused (a size that must be positive)
    std::span<const int> only{};  ///< a Whole option: only these values of the range, where not empty
};

/// One row of an options table: field `member` of the options struct S,
/// whose declaration holds its default and its documentation.
template <class S, class T>
struct OptionRow {
    /// The field's name, which every front end gives it: collide --json's
    /// and a --batch line's key, the Python keyword and attribute; collide's
    /// flag is the name with '-' for '_' ("--max-passes"), after a prefix
    /// for VolumeOptions ("--volume-").
    const char* name;
    T S::*member;
    const char* help;     ///< one line, as collide --help gives it
    OptionRange range{};  ///< Whole, Number, MaybeNumber: the values validate() accepts
    /// Word: each enum value's word, in enum order (kModeNames, ...).
    std::span<const char* const> words{};
    static constexpr OptionKind kind = option_kind<T>();
};

}  // namespace abcd
