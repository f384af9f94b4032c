// A campaign's draws from the counter-based stream, and their text: no
// equation of the paper; the uniform, normal and uniform-integer transforms
// are Boost's over the stream's words (docs/campaigns.md).

#include "core/study/campaign_draw.hpp"

#include <fmt/format.h>

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <sstream>

#include "core/model/random_stream.hpp"
#include "core/scenario/scenario_spec.hpp"

namespace barsim {
namespace {

double unit_normal(CounterWords& words) { return boost::random::normal_distribution<double>()(words); }

/// [[vary]] v's value for sample k, from its words.
void draw_one(const VarySpec& v, std::int64_t k, CounterWords words, toml::array& out) {
  switch (v.distribution) {
    case Distribution::kUniform:
      out.push_back(v.low + (v.high - v.low) * boost::random::uniform_01<double>()(words));
      return;
    case Distribution::kNormal:
      out.push_back(v.mean + v.std * unit_normal(words));
      return;
    case Distribution::kRelativeNormal:
      out.push_back(v.own_value * (1.0 + v.std * unit_normal(words)));
      return;
    case Distribution::kChoice: {
      const std::size_t n = v.values.size();
      const std::size_t pick = boost::random::uniform_int_distribution<std::size_t>(0, n - 1)(words);
      v.values[pick].visit([&](const auto& value) { out.push_back(value); });
      return;
    }
    case Distribution::kList: {
      const auto n = static_cast<std::int64_t>(v.values.size());
      v.values[static_cast<std::size_t>(k % n)].visit([&](const auto& value) { out.push_back(value); });
      return;
    }
  }
}

}  // namespace

SampleDraw draw_sample(const CampaignSpec& spec, std::int64_t k) {
  const RandomStream stream(spec.seed, RandomSource::kCampaign);
  SampleDraw d;
  d.sample = k;
  d.seed = stream.words(k, kSampleSeedSlot)() & kMaxSeed;
  for (std::size_t i = 0; i < spec.vary.size(); ++i) {
    draw_one(spec.vary[i], k, stream.words(k, static_cast<std::uint32_t>(i)), d.values);
  }
  return d;
}

std::string toml_text(const toml::node& value) {
  if (const auto x = value.value_exact<double>()) {
    std::string text = fmt::format("{}", *x);  // the shortest form, a float's point kept
    if (std::isfinite(*x) && text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
  }
  if (const toml::array* array = value.as_array()) {
    std::string text = "[";
    for (const toml::node& element : *array) text += (text.size() > 1 ? ", " : "") + toml_text(element);
    return text + "]";
  }
  std::ostringstream out;  // strings in double quotes, as basic strings
  value.visit([&](const auto& v) { out << toml::toml_formatter(v, toml::format_flags::none); });
  return out.str();
}

VariedValue varied_value(const toml::node& value) {
  if (const auto b = value.value_exact<bool>()) return VariedValue{*b ? "true" : "false", *b ? 1.0 : 0.0};
  if (const auto i = value.value_exact<std::int64_t>())
    return VariedValue{fmt::format("{}", *i), static_cast<double>(*i)};
  if (const auto x = value.value_exact<double>()) return VariedValue{fmt::format("{}", *x), *x};
  return VariedValue{toml_text(value), std::nullopt};
}

}  // namespace barsim
