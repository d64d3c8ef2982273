#include "quality/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace stinr::quality {
namespace {

struct Row {
  std::string id, klass, psf, solver, size;
  double photons = 0;
  bool standard = false;
  double d_psnr = 0, d_ssim = 0, d_still = 0, d_moving = 0, seconds = 0, at_ceiling = 0;
  double f_psnr = 0, f_ssim = 0, f_still = 0, f_moving = 0, f_tv = 0, f_seconds = 0;
  double a_psnr = 0, a_ssim = 0, a_still = 0, a_moving = 0, a_tv = 0;
  long still_px = 0, moving_px = 0;
  bool motion = false;
  double epe_moving = 0, zero_moving = 0, epe_still = 0, accel = 0, accel_true = 0;
  long epe_moving_px = 0, epe_still_px = 0;
  bool moving_scene() const { return klass != "still"; }
  double best_baseline() const { return std::max(f_psnr, a_psnr); }
};

Row row_of(const Json& r) {
  const Json &c = r["case"], &b = r["baselines"], &d = r["default"];
  const Json &f = b["fista"]["best"], &a = b["fista_avg"]["best"];
  Row w;
  w.id = c["id"].str(), w.klass = c["class"].str(), w.psf = c["psf"].str(), w.photons = c["photons"].number();
  w.standard = c["standard"].boolean();
  char size[64];
  std::snprintf(size, sizeof size, "%.0fx%.0f x%.0f %s", c["height"].number(), c["width"].number(), c["frames"].number(),
                c["channels"].number() == 3 ? "RGB" : "mono");
  w.size = size;
  w.solver = d["solver"].str();
  w.d_psnr = d["psnr"].number(), w.d_ssim = d["ssim"].number(), w.d_still = d["psnr_still"].number(), w.d_moving = d["psnr_moving"].number();
  w.seconds = d["seconds"].number(), w.at_ceiling = d["at_ceiling"].number();
  w.still_px = long(d["still_px"].number()), w.moving_px = long(d["moving_px"].number());
  w.f_psnr = f["psnr"].number(), w.f_ssim = f["ssim"].number(), w.f_still = f["psnr_still"].number(), w.f_moving = f["psnr_moving"].number();
  w.f_tv = f["tv"].number(), w.f_seconds = f["seconds"].number();
  w.a_psnr = a["psnr"].number(), w.a_ssim = a["ssim"].number(), w.a_still = a["psnr_still"].number(), w.a_moving = a["psnr_moving"].number();
  w.a_tv = a["tv"].number();
  if (d.has("motion")) {
    const Json& m = d["motion"];
    w.motion = true;
    w.epe_moving = m["epe_moving"].number(), w.zero_moving = m["zero_moving"].number(), w.epe_still = m["epe_still"].number();
    w.accel = m["accel"].number(), w.accel_true = m["accel_true"].number();
    w.epe_moving_px = long(m["moving_px"].number()), w.epe_still_px = long(m["still_px"].number());
  }
  return w;
}

std::string f2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}
std::string f3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
std::string sgn(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.2f", v);
  return b;
}
std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0e", v);
  return b;
}
std::string frac(long k, long n) { return std::to_string(k) + " of " + std::to_string(n); }

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

namespace {

// One line per case.
std::string case_table(const std::vector<Row>& rows) {
  std::string out;
  out += "| case | scene | solver | default | FISTA-TV best (tv) | averaged best (tv) | d | moving | still | EPE moving (none) | still EPE | accel (true) | s |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& w : rows) {
    out += "| " + w.id + " | " + w.size + " | " + w.solver + " | " + f2(w.d_psnr) + " / " + f3(w.d_ssim) + " | " + f2(w.f_psnr) + " / " +
           f3(w.f_ssim) + " (" + sci(w.f_tv) + ") | " + f2(w.a_psnr) + " / " + f3(w.a_ssim) + " (" + sci(w.a_tv) + ") | " +
           sgn(w.d_psnr - w.best_baseline()) + " | " + (w.moving_px > 0 ? f2(w.d_moving) + " / " + f2(w.f_moving) : "-") + " | " +
           (w.still_px > 0 ? f2(w.d_still) + " / " + f2(w.a_still) : "-") + " | " +
           (w.motion && w.epe_moving_px > 0 ? f2(w.epe_moving) + " (" + f2(w.zero_moving) + ")" : "-") + " | " +
           (w.motion && w.epe_still_px > 0 ? f2(w.epe_still) : "-") + " | " +
           (w.motion ? f2(w.accel) + " (" + f2(w.accel_true) + ")" : "-") + " | " + std::to_string(int(std::lround(w.seconds))) + " |\n";
  }
  return out;
}

std::string class_means(const std::vector<Row>& rows) {
  // Means by class and photon level.
  std::string out = "\n## Means by class and photons\n\n| class | photons | cases | default - FISTA-TV best | default - max(best, averaged) | SSIM - FISTA-TV's | INR runs |\n|---|---|---|---|---|---|---|\n";
  std::map<std::pair<std::string, double>, std::vector<const Row*>> groups;
  for (const Row& w : rows) groups[{w.klass, w.photons}].push_back(&w);
  for (const auto& [key, g] : groups) {
    double df = 0, db = 0, ds = 0;
    int inr = 0;
    for (const Row* w : g) df += w->d_psnr - w->f_psnr, db += w->d_psnr - w->best_baseline(), ds += w->d_ssim - w->f_ssim, inr += w->solver == "inr";
    const double n = double(g.size());
    out += "| " + key.first + " | " + f2(key.second).substr(0, f2(key.second).size() - 3) + " | " + std::to_string(g.size()) + " | " +
           sgn(df / n) + " | " + sgn(db / n) + " | " + sgn(ds / n) + " | " + std::to_string(inr) + " |\n";
  }
  return out;
}

// The targets, each as the fraction of its cases that meet it; the cases below a floor into misses.
std::string targets(const std::vector<Row>& rows, std::vector<std::string>& misses) {
  long n_low = 0, all4 = 0, k_psnr = 0, k_ssim = 0, k_moving = 0, k_still = 0, k_floor = 0, n_bright = 0, k_bright = 0, n_still = 0,
       k_stillscene = 0, n_motion = 0, k_epe = 0, n_still_epe = 0, k_still_epe = 0, n_ceiling = 0, k_ceiling = 0;
  for (const Row& w : rows) {
    if (w.moving_scene() && w.photons <= 50) {
      ++n_low;
      const bool p = w.d_psnr >= w.best_baseline() + kMovingMargin, s = w.d_ssim > std::max(w.f_ssim, w.a_ssim);
      const bool m = w.moving_px == 0 || w.d_moving >= w.f_moving, st = w.still_px == 0 || w.d_still >= w.a_still - kStillSlack;
      k_psnr += p, k_ssim += s, k_moving += m, k_still += st, all4 += p && s && m && st;
      k_floor += w.d_psnr >= w.f_psnr + kMovingFloor;
      if (w.d_psnr < w.f_psnr + kMovingFloor) misses.push_back(w.id + ": " + sgn(w.d_psnr - w.f_psnr) + " dB against FISTA-TV best");
    } else if (w.moving_scene()) {
      ++n_bright;
      k_bright += w.d_psnr >= w.f_psnr - kBrightSlack;
      if (w.d_psnr < w.f_psnr - kBrightSlack) misses.push_back(w.id + ": " + sgn(w.d_psnr - w.f_psnr) + " dB against FISTA-TV best");
    } else {
      ++n_still;
      k_stillscene += w.d_psnr >= w.a_psnr - kStillSceneSlack;
      if (w.d_psnr < w.a_psnr - kStillSceneSlack) misses.push_back(w.id + ": " + sgn(w.d_psnr - w.a_psnr) + " dB against averaged best");
    }
    if (w.motion && w.epe_moving_px > 0) ++n_motion, k_epe += w.epe_moving < w.zero_moving;
    if (w.motion && w.epe_still_px > 0) ++n_still_epe, k_still_epe += w.epe_still <= kStillEpe;
    if (w.solver == "inr") ++n_ceiling, k_ceiling += w.at_ceiling <= 1e-3;
  }
  std::string out = "\n## Targets\n\n";
  out += "- Moving scenes at 10-50 photons (" + std::to_string(n_low) + " cases): all four met in " + frac(all4, n_low) +
         " (target: 90%); PSNR >= max(FISTA-TV best, averaged best) + " + f2(kMovingMargin) + " dB in " + frac(k_psnr, n_low) +
         "; SSIM above both in " + frac(k_ssim, n_low) + "; moving pixels >= FISTA-TV's in " + frac(k_moving, n_low) +
         "; still pixels >= averaged's - " + f2(kStillSlack) + " dB in " + frac(k_still, n_low) + "; never below FISTA-TV best " +
         f2(kMovingFloor) + " dB: " + frac(k_floor, n_low) + ".\n";
  out += "- Moving scenes at 200-1000 photons (" + std::to_string(n_bright) + " cases): within " + f2(kBrightSlack) +
         " dB of FISTA-TV best or above in " + frac(k_bright, n_bright) + ".\n";
  out += "- Still scenes (" + std::to_string(n_still) + " cases): at least averaged best - " + f2(kStillSceneSlack) + " dB in " +
         frac(k_stillscene, n_still) + ".\n";
  out += "- Motion: endpoint error on the moving object below no motion's in " + frac(k_epe, n_motion) + "; |motion| on the still parts at most " +
         f2(kStillEpe) + " px in " + frac(k_still_epe, n_still_epe) + ".\n";
  out += "- Output range: at most 0.1% of values at the INR's ceiling in " + frac(k_ceiling, n_ceiling) + " INR runs.\n";
  return out;
}

// The default INR's time on the standard-size cases, beside FISTA-TV's.
std::string timing(const std::vector<Row>& rows) {
  std::string out;
  std::vector<double> t, tf;
  for (const Row& w : rows)
    if (w.standard && w.solver == "inr") t.push_back(w.seconds), tf.push_back(w.f_seconds);
  if (!t.empty()) {
    std::sort(t.begin(), t.end());
    out += "- Time: the default INR on the " + std::to_string(t.size()) + " cases of 72x96 x 12 frames: median " + f2(median(t)) +
           " s (" + f2(t.front()) + " to " + f2(t.back()) + "), FISTA-TV at one weight beside it: median " + f2(median(tf)) + " s.\n";
  }
  return out;
}

}  // namespace

namespace {

// The run beside the variant: per case, per class and photons, and its targets.
std::string beside_section(const std::vector<Json>& records, const std::vector<Row>& rows, const std::string& variant,
                           const std::string& beside) {
  struct B {
    const Row* w;
    std::string solver;
    double psnr, ssim, still, moving, seconds, tv, tv_time;
  };
  std::vector<B> bs;
  for (size_t i = 0; i < records.size(); ++i) {
    if (!records[i].has("beside")) continue;
    const Json& b = records[i]["beside"];
    bs.push_back({&rows[i], b["solver"].str(), b["psnr"].number(), b["ssim"].number(), b["psnr_still"].number(), b["psnr_moving"].number(),
                  b["seconds"].number(), b["tv"].number(), b.has("tv_time") ? b["tv_time"].number() : NAN});
  }
  if (bs.empty()) return "";
  std::string out = "\n## " + beside + " beside the baselines\n\n| case | " + beside +
                    " (tv, tv_time) | - FISTA-TV best | - averaged best | moving (" + beside + " / FISTA-TV) | still (" + beside +
                    " / averaged) | " + variant + " - " + beside + " | s |\n|---|---|---|---|---|---|---|---|\n";
  for (const B& b : bs) {
    const Row& w = *b.w;
    out += "| " + w.id + " | " + f2(b.psnr) + " / " + f3(b.ssim) + " (" + sci(b.tv) + ", " + (std::isfinite(b.tv_time) ? f2(b.tv_time) : "-") +
           ") | " + sgn(b.psnr - w.f_psnr) + " | " + sgn(b.psnr - w.a_psnr) + " | " +
           (w.moving_px > 0 ? f2(b.moving) + " / " + f2(w.f_moving) : "-") + " | " + (w.still_px > 0 ? f2(b.still) + " / " + f2(w.a_still) : "-") +
           " | " + sgn(w.d_psnr - b.psnr) + " | " + f2(b.seconds) + " |\n";
  }
  out += "\n| class | photons | cases | " + beside + " - FISTA-TV best | - max(best, averaged) | moving px - FISTA-TV's | still px - averaged's | SSIM - FISTA-TV's |\n|---|---|---|---|---|---|---|---|\n";
  std::map<std::pair<std::string, double>, std::vector<const B*>> groups;
  for (const B& b : bs) groups[{b.w->klass, b.w->photons}].push_back(&b);
  for (const auto& [key, g] : groups) {
    double df = 0, db = 0, dm = 0, dst = 0, ds = 0;
    int nm = 0, ns = 0;
    for (const B* b : g) {
      df += b->psnr - b->w->f_psnr, db += b->psnr - b->w->best_baseline(), ds += b->ssim - b->w->f_ssim;
      if (b->w->moving_px > 0) dm += b->moving - b->w->f_moving, ++nm;
      if (b->w->still_px > 0) dst += b->still - b->w->a_still, ++ns;
    }
    const double n = double(g.size());
    out += "| " + key.first + " | " + f2(key.second).substr(0, f2(key.second).size() - 3) + " | " + std::to_string(g.size()) + " | " +
           sgn(df / n) + " | " + sgn(db / n) + " | " + (nm ? sgn(dm / nm) : "-") + " | " + (ns ? sgn(dst / ns) : "-") + " | " + sgn(ds / n) + " |\n";
  }
  // Its targets, and the variant's INR against it.
  long n_low = 0, k_floor = 0, n_still = 0, k_still = 0, n_inr = 0, k_inr = 0;
  double gain = 0, worst = 1e9, inr_sum = 0;
  std::vector<double> secs, fsecs;
  std::string low;
  for (const B& b : bs) {
    const Row& w = *b.w;
    if (w.standard) secs.push_back(b.seconds), fsecs.push_back(w.f_seconds);
    if (w.moving_scene() && w.photons <= 50) {
      ++n_low, gain += b.psnr - w.f_psnr, worst = std::min(worst, b.psnr - w.f_psnr);
      k_floor += b.psnr - w.f_psnr >= kBesideFloor;
      if (b.psnr - w.f_psnr < kBesideFloor) low += "- " + w.id + ": " + sgn(b.psnr - w.f_psnr) + " dB against FISTA-TV best\n";
      if (w.solver == "inr") ++n_inr, k_inr += w.d_psnr > b.psnr, inr_sum += w.d_psnr - b.psnr;
    } else if (!w.moving_scene()) {
      ++n_still, k_still += b.psnr >= w.a_psnr - kStillSceneSlack;
      if (b.psnr < w.a_psnr - kStillSceneSlack) low += "- " + w.id + ": " + sgn(b.psnr - w.a_psnr) + " dB against averaged best\n";
    }
  }
  out += "\n### Targets of " + beside + "\n\n";
  if (n_low)
    out += "- Moving scenes at 10-50 photons (" + std::to_string(n_low) + " cases): the mean against FISTA-TV best " + sgn(gain / double(n_low)) +
           " dB (target " + sgn(kBesideGain) + "), the worst " + sgn(worst) + " dB; at least FISTA-TV best " + f2(kBesideFloor) + " dB in " +
           frac(k_floor, n_low) + ".\n";
  if (n_still)
    out += "- Still scenes (" + std::to_string(n_still) + " cases): at least averaged best - " + f2(kStillSceneSlack) + " dB in " + frac(k_still, n_still) + ".\n";
  if (n_inr)
    out += "- The " + variant + "'s INR against " + beside + " on the " + std::to_string(n_inr) + " moving cases at 10-50 photons where it ran: ahead in " +
           frac(k_inr, n_inr) + ", by " + sgn(inr_sum / double(n_inr)) + " dB on the mean.\n";
  if (!secs.empty())
    out += "- Time on the " + std::to_string(secs.size()) + " cases of 72x96 x 12 frames: median " + f2(median(secs)) + " s, FISTA-TV at one weight " +
           f2(median(fsecs)) + " s.\n";
  if (!low.empty()) out += "\nBelow its floor:\n" + low;
  return out;
}

}  // namespace

std::string summary_markdown(const std::vector<Json>& records, const std::string& variant) { return summary_markdown(records, variant, ""); }

std::string summary_markdown(const std::vector<Json>& records, const std::string& variant, const std::string& beside) {
  std::vector<Row> rows;
  for (const Json& r : records) rows.push_back(row_of(r));
  std::string out = "# Scene benchmark: " + std::to_string(rows.size()) + " case(s), variant " + variant + "\n\n";
  out += "PSNR dB / SSIM after the scale fit; FISTA-TV and averaged FISTA at their best weights on the truth; d = default "
         "- max(FISTA-TV best, averaged best); moving and still: PSNR on those pixels (default / FISTA-TV, default / "
         "averaged); EPE: the motion's endpoint error on the moving object (no motion's), |motion| on its still parts.\n\n";
  out += case_table(rows) + class_means(rows);
  std::vector<std::string> misses;
  out += targets(rows, misses) + timing(rows);
  if (!misses.empty()) {
    out += "\nBelow the floor:\n";
    for (const std::string& m : misses) out += "- " + m + "\n";
  }
  if (!beside.empty()) out += beside_section(records, rows, variant, beside);
  return out;
}

}  // namespace stinr::quality
