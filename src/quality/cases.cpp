#include "quality/cases.hpp"

#include <algorithm>
#include <cstdio>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "sim/procedural.hpp"

namespace stinr::quality {

const std::vector<std::string>& bench_psfs() {
  static const std::vector<std::string> p = {"microlens", "real8", "real16"};
  return p;
}

int real_psf_factor(const std::string& psf) {
  if (psf == "microlens") return 0;
  if (psf == "real8") return 8;
  if (psf == "real16") return 16;
  bad_input("PSF kind '" + psf + "' does not exist; the kinds: microlens, real8, real16");
}

const std::vector<double>& bench_photons() {
  static const std::vector<double> p = {10, 50, 200, 1000};
  return p;
}

const std::vector<std::string>& bench_splits() {
  static const std::vector<std::string> s = {"tune", "test"};
  return s;
}

std::vector<BenchCase> bench_cases(const std::string& split) {
  // The splits' seeds are disjoint ranges, so no scene of one is a scene of the other.
  uint64_t base = 0;
  if (split == "tune") base = 1000;
  else if (split == "test") base = 2000;
  else bad_input("split '" + split + "' does not exist; the splits: tune, test");
  struct Size {
    int h, w;
  };
  // Landscape and portrait, 48 x 64 to 128 x 160; the real16 PSF is 75 x 100, so its cases stay
  // at or below 72 x 96.
  static const Size sizes[] = {{48, 64}, {64, 48}, {60, 80}, {72, 96}, {96, 72}, {96, 128}, {128, 160}};
  static const int lengths[] = {8, 10, 12, 16, 20, 25};
  std::vector<BenchCase> out;
  uint64_t index = 0;
  for (const std::string& klass : scene_classes())
    for (double photons : bench_photons())
      for (const std::string& psf : bench_psfs()) {
        BenchCase c;
        c.split = split, c.klass = klass, c.psf = psf, c.photons = photons;
        c.seed = base + index++;
        Rng r(c.seed * 0xD1B54A32D192ED03ull + 7);
        const bool small_psf = psf == "real16";
        if (r.uniform() < 1.f / 3.f) {
          c.height = 72, c.width = 96, c.frames = 12;
        } else {
          const int n = small_psf ? 4 : 7;  // the first four sizes fit 75 x 100
          const Size s = sizes[r.next() % uint64_t(n)];
          c.height = s.h, c.width = s.w;
          c.frames = lengths[r.next() % 6];
        }
        c.channels = r.uniform() < 0.5f ? 1 : 3;
        char id[96];
        std::snprintf(id, sizeof id, "%s-%s-p%.0f-%s-%llu", split.c_str(), klass.c_str(), photons, psf.c_str(),
                      (unsigned long long)c.seed);
        c.id = id;
        out.push_back(c);
      }
  return out;
}

std::vector<BenchCase> select_cases(const std::string& split, const CaseFilter& f) {
  auto has = [](const auto& list, const auto& v) { return list.empty() || std::find(list.begin(), list.end(), v) != list.end(); };
  for (const std::string& c : f.classes)
    if (std::find(scene_classes().begin(), scene_classes().end(), c) == scene_classes().end())
      bad_input("--classes " + c + ": not a scene class (translate, rotate, deform, thin, movers, still)");
  for (const std::string& p : f.psfs) real_psf_factor(p);
  for (double p : f.photons)
    if (std::find(bench_photons().begin(), bench_photons().end(), p) == bench_photons().end())
      bad_input("--photons " + num(p) + ": the benchmark's photon levels are 10, 50, 200, 1000");
  std::vector<BenchCase> out;
  for (const BenchCase& c : bench_cases(split))
    if (has(f.classes, c.klass) && has(f.psfs, c.psf) && has(f.photons, c.photons) && (!f.standard_only || c.standard()))
      out.push_back(c);
  if (out.empty()) bad_input("no case of the " + split + " split matches the selection (--classes, --photons, --psfs)");
  return out;
}

}  // namespace stinr::quality
