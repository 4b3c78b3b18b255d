#include "media/registry.h"
#include "media/factories.h"

namespace musa {

namespace {
// Entries of "media" carry the "name" other objects refer to them by.
Registry<const Medium>::Factory named(MediumPtr (*f)(const Props &)) {
    return [f](const Props &p, LoadContext &) {
        p.ignore({"name"});
        return f(p);
    };
}
MediumPtr homogeneous(const Props &p) { return createHomogeneousMedium(p); }
}  // namespace

const Registry<const Medium> &mediumRegistry() {
    static const Registry<const Medium> r = [] {
        Registry<const Medium> reg("medium", "homogeneous");
        reg.add({"homogeneous"}, named(homogeneous));
        reg.add({"heterogeneous", "grid", "gridvolume", "uniformgrid"}, named(createHeterogeneousMedium));
        return reg;
    }();
    return r;
}

}  // namespace musa
