// Orchard presets. Row width, tree spacing and trunk diameter are the averages of
// Table I of Durand-Petiteville et al. (RA-L 2018); trunk and canopy heights are
// not in the paper and were chosen to look like the orchards of its Fig. 6
// (low-branching plum and almond, taller walnut trunks).
#include <string>
#include <vector>

#include "framework/errors.h"
#include "synth/orchard_scene.h"

namespace orchard {

namespace {

struct Species {
  const char* name;
  double rowWidth, treeSpacing, trunkDiameter, trunkHeight, canopyRadius, canopyBottom;
};

// Canopy radii leave a lane of 1-2 m between rows, as in commercial orchards
// where the canopies of neighbouring rows nearly meet above the lane.
const Species kSpecies[] = {
    {"plum", 5.0, 3.0, 0.50, 0.9, 1.6, 1.0},
    {"walnut", 4.0, 3.5, 0.35, 1.1, 1.4, 1.1},
    {"almond", 6.0, 2.5, 0.35, 0.8, 1.9, 1.0},
};

bool consume(std::string& s, const std::string& prefix) {
  if (s.compare(0, prefix.size(), prefix) != 0) return false;
  s.erase(0, prefix.size());
  return true;
}

}  // namespace

OrchardLayout orchardLayout(const std::string& name) {
  for (const Species& sp : kSpecies) {
    std::string rest = name;
    if (!consume(rest, sp.name)) continue;
    OrchardLayout l;
    l.name = name;
    l.rowWidth = sp.rowWidth;
    l.treeSpacing = sp.treeSpacing;
    l.trunkDiameter = sp.trunkDiameter;
    l.trunkHeight = sp.trunkHeight;
    l.canopyRadius = sp.canopyRadius;
    l.canopyBottom = sp.canopyBottom;
    l.vShaped = consume(rest, "-v");
    if (l.vShaped) {
      // V (Tatura-like) trees fork low so the two leaders open early.
      l.trunkHeight = 0.6;
    }
    if (rest == "-spring") {
      l.leafy = true;
      if (l.vShaped) l.canopyBottom = 0.9;
      return l;
    }
    if (rest == "-winter") {
      // No leaves: the "canopy bottom" is where the lowest branches leave the
      // trunk, above which trunk pixels are not counted as trunk evidence.
      l.leafy = false;
      l.canopyBottom = l.trunkHeight + 0.1;
      return l;
    }
    break;
  }
  std::string known;
  for (const auto& n : orchardLayoutNames()) known += (known.empty() ? "" : ", ") + n;
  throw ParamError("orchard layout '" + name + "' is unknown (known: " + known + ")");
}

std::vector<std::string> orchardLayoutNames() {
  return {"plum-winter",   "plum-spring",   "walnut-spring", "almond-spring",
          "plum-v-winter", "walnut-winter", "almond-winter"};
}

}  // namespace orchard
