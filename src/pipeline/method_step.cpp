#include "pipeline/method_step.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "pipeline/baselines.hpp"
#include "pipeline/udn_run.hpp"
#include "recon/admm.hpp"
#include "recon/fista.hpp"
#include "recon/wiener.hpp"

namespace stinr::pipeline {

MethodStep method_step(Backend& be, const std::string& method, const Video& psf, DiffuserModel& A, const View& y,
                       int frames, int steps) {
  MethodStep m;
  if (method == "admm") {
    AdmmConfig cfg;
    cfg.iterations = steps + 2;
    auto alg = std::make_shared<Admm>(be, psf, y, frames, cfg);
    m.step = [a = alg.get()] { a->step(); };
    m.state = alg;
  } else if (method == "wiener") {
    auto x = std::shared_ptr<Buffer>(be.alloc(y.count));
    auto wf = std::make_shared<Wiener>(be, psf, frames, kDefaultWienerLambda);
    m.step = [w = wf.get(), x = x.get(), y] { w->solve(y, *x); };
    m.state = std::make_shared<std::pair<std::shared_ptr<Buffer>, std::shared_ptr<Wiener>>>(x, wf);
  } else if (method == "udn-small" || method == "udn-paper") {  // one frame: each is fitted alone
    struct Fit {
      Udn net;
      BufferPtr r, dx;
      std::unique_ptr<UdnFrameFit> fit;
      Fit(Backend& be, const std::string& preset, int h, int w) : net(be, udn_preset(preset), 1, h, w) {}
    };
    auto f = std::make_shared<Fit>(be, method, psf.shape.height, psf.shape.width);
    f->r = be.alloc(y.count), f->dx = be.alloc(y.count);
    m.max_steps = 3, m.warm_up = 1;
    f->fit = std::make_unique<UdnFrameFit>(UdnFrameFit{be, f->net, A, y, *f->r, *f->dx, std::min(steps, m.max_steps) + 1});
    m.step = [p = f.get()] { p->fit->step(); };
    m.state = f;
  } else if (method == "fista" || method == "fista-avg" || method == "fista-st") {
    FistaConfig cfg;
    cfg.weight = kDefaultTvFista;
    cfg.iterations = steps + 2;
    if (method == "fista-st") cfg.time = TimeTerm{1.f, true};  // the frames jointly
    auto f = std::make_shared<Fista>(A, y, cfg);
    m.step = [p = f.get()] { p->step(); };
    m.state = f;
  } else {
    bad_input("method_step: no method '" + method + "'");
  }
  return m;
}

}  // namespace stinr::pipeline
