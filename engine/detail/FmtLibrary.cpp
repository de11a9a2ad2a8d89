// {fmt}'s compiled part, built into cropline instead of loaded from libfmt.so: one shared library
// fewer for the dynamic loader to map and relocate at every start of a process, and the
// executables can link libstdc++ statically. The instantiations are those libfmt itself
// provides (its src/format.cc for the {fmt} 9 headers this project builds against).

#include <fmt/format-inl.h>

static_assert(FMT_VERSION / 10000 == 9, "the instantiations below are {fmt} 9's");

FMT_BEGIN_NAMESPACE
namespace detail {

template auto dragonbox::to_decimal(float x) noexcept -> dragonbox::decimal_fp<float>;
template auto dragonbox::to_decimal(double x) noexcept -> dragonbox::decimal_fp<double>;

template locale_ref::locale_ref(const std::locale& loc);
template auto locale_ref::get<std::locale>() const -> std::locale;

template auto thousands_sep_impl(locale_ref) -> thousands_sep_result<char>;
template auto decimal_point_impl(locale_ref) -> char;
template void buffer<char>::append(const char*, const char*);
template void vformat_to(buffer<char>&, string_view, basic_format_args<FMT_BUFFER_CONTEXT(char)>,
                         locale_ref);

template auto thousands_sep_impl(locale_ref) -> thousands_sep_result<wchar_t>;
template auto decimal_point_impl(locale_ref) -> wchar_t;
template void buffer<wchar_t>::append(const wchar_t*, const wchar_t*);

}  // namespace detail
FMT_END_NAMESPACE
