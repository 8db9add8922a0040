#pragma once
// The kitchen levels (kitchen_generator.h) as data: one KitchenRecipe per
// level, and BuildKitchen, which lays a recipe out in a KitchenLayout.
//
// Each recipe entry corresponds to a fixed point in the layout's random
// stream: BuildKitchen draws in the same order for every recipe (a count
// whose range is a single value draws nothing), so a (level, seed) gives the
// same layout as long as the recipes and that order stay as they are.
// Internal to engine/scenegen.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/scenegen/kitchen_layout_internal.h"

namespace automoma::scenegen_internal {

/// A length drawn in [lo, hi] (Stream::Cm).
struct Range {
  double lo = 0, hi = 0;
};

/// A count drawn in [lo, hi] (Stream::Int; nothing is drawn when lo == hi);
/// fewer than `min` placed fail the layout with `too_few`.
struct CountRecipe {
  int lo = 0, hi = 0;
  int min = 0;
  std::string too_few;
};

/// One piece of a run: an object, or a plain counter whose width is drawn.
struct PieceRecipe {
  std::optional<ObjectKind> object;
  Range width;  // plain counter only
};

/// Where a run starts along its wall (t0).
struct RunStart {
  enum class Kind {
    kCorner,       // t0 = 0
    kDrawn,        // t0 drawn in `range`
    kWithMargin,   // t0 drawn in [margin, wall length − run length − margin]
    kEndAtCorner,  // the run ends at the wall's far corner
  } kind = Kind::kCorner;
  Range range;        // kDrawn
  double margin = 0;  // kWithMargin
};

struct RunRecipe {
  char side = 'N';
  std::vector<PieceRecipe> pieces;  // drawn in this order, then shuffled
  /// At most one extra piece before the shuffle: the first whose chance
  /// comes up, tried in order.
  std::vector<std::pair<double, PieceRecipe>> extra_piece;
  std::optional<ObjectKind> end_piece;  // after the shuffle, at the open end (the fridge)
  RunStart start;
  /// Wall cabinets over the run (its end piece aside), after the task
  /// cabinet; none when hi is 0. Runs in KitchenRecipe::late_runs get none.
  CountRecipe wall_cabinets;
};

/// A free-standing box (island, rectangular table) of drawn footprint.
struct BoxRecipe {
  Range x, y;
  double clearance = 0;  // from every other element, xy, m
};

struct TableRecipe {
  double round_chance = 0;  // else rectangular
  Range radius;             // round top
  BoxRecipe rectangle;      // rectangular top; its clearance applies to both
  int chairs = 0;
};

/// The galley's room: as long as its first run plus the fridge door's
/// clearance and a drawn slack, as deep as its two facing runs' fronts plus
/// a drawn aisle.
struct GalleyRoom {
  Range slack;
  Range aisle;
};

struct KitchenRecipe {
  /// Room size before the seed's room draw adds up to 0.4 m to each side;
  /// ignored for a galley.
  double base_x = 0, base_y = 0;
  std::optional<GalleyRoom> galley;
  std::string walls;  // of "NESW"
  /// Laid out with the room; the task wall cabinet goes over the first. For
  /// a galley, the first two face each other.
  std::vector<RunRecipe> runs;
  /// Laid out after the wall cabinets (a short side run: an L shape).
  std::vector<RunRecipe> late_runs;
  std::optional<BoxRecipe> island;
  std::optional<TableRecipe> table;
  std::optional<CountRecipe> worktop_clutter;
  std::optional<CountRecipe> floor_clutter;
};

/// The recipe of `level` (kMinKitchenLevel..kMaxKitchenLevel).
const KitchenRecipe& KitchenRecipeOf(int level);

/// Room dimensions: a seed-only draw (r_x, r_y in [0, 1)) scaled per level,
/// so the room of a seed shrinks as the level rises.
struct RoomDraw {
  double rx, ry;
};

/// Lays `recipe` out in `layout` (which records why, when it fails).
void BuildKitchen(const KitchenRecipe& recipe, const RoomDraw& room, const ObjectInfos& objects,
                  KitchenLayout& layout);

}  // namespace automoma::scenegen_internal
