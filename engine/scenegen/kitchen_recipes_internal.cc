#include "engine/scenegen/kitchen_recipes_internal.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/scenegen/kitchen_generator.h"

namespace automoma::scenegen_internal {
namespace {

constexpr ObjectKind kBase = ObjectKind::kBaseCabinet;
constexpr ObjectKind kDish = ObjectKind::kDishwasher;
constexpr ObjectKind kFridge = ObjectKind::kFridge;

PieceRecipe Obj(ObjectKind kind) { return {kind, {}}; }
PieceRecipe Plain(double lo, double hi) { return {std::nullopt, {lo, hi}}; }

CountRecipe Count(int lo, int hi, int min = 0, std::string too_few = "") {
  return {lo, hi, min, std::move(too_few)};
}

RunStart DrawnStart(Range range) {
  RunStart start;
  start.kind = RunStart::Kind::kDrawn;
  start.range = range;
  return start;
}

// Levels 3–5 share the north run: two drawer cabinets, the dishwasher and a
// counter in random order, the fridge at the open (east) end.
RunRecipe NorthRunWithAppliances() {
  RunRecipe run;
  run.side = 'N';
  run.pieces = {Obj(kBase), Obj(kBase), Obj(kDish), Plain(0.6, 0.9)};
  run.end_piece = kFridge;
  run.wall_cabinets = Count(2, 2, 1, "no second wall cabinet");
  return run;
}

// Level 1: open room, one counter somewhere along the back wall.
KitchenRecipe Level1() {
  KitchenRecipe k;
  k.base_x = 4.8;
  k.base_y = 4.4;
  k.walls = "N";
  RunRecipe& run = k.runs.emplace_back();
  run.side = 'N';
  run.pieces = {Plain(1.2, 2.4)};
  run.start.kind = RunStart::Kind::kWithMargin;
  run.start.margin = 0.6;
  return k;
}

// Level 2: a run of drawer cabinets and counters from the west corner.
KitchenRecipe Level2() {
  KitchenRecipe k;
  k.base_x = 4.6;
  k.base_y = 4.2;
  k.walls = "NW";
  RunRecipe& run = k.runs.emplace_back();
  run.side = 'N';
  run.pieces = {Obj(kBase), Obj(kBase), Plain(0.6, 1.2)};
  run.extra_piece = {{0.5, Obj(kBase)}, {0.5, Plain(0.6, 0.9)}};
  run.wall_cabinets = Count(1, 2);
  return k;
}

// Level 3: appliances; a wall on each side.
KitchenRecipe Level3() {
  KitchenRecipe k;
  k.base_x = 4.4;
  k.base_y = 4.0;
  k.walls = "NWE";
  k.runs = {NorthRunWithAppliances()};
  return k;
}

// Level 4: four walls, a short west run from the south corner (L shape), an island.
KitchenRecipe Level4() {
  KitchenRecipe k = Level3();
  k.walls = "NESW";
  RunRecipe& west = k.late_runs.emplace_back();
  west.side = 'W';
  west.pieces = {Obj(kBase), Plain(0.6, 1.2)};
  west.start = DrawnStart({0.0, 0.3});
  k.island = BoxRecipe{{1.2, 1.8}, {0.7, 0.9}, 0.8};
  return k;
}

// Level 5: level 4 with a table, chairs and clutter. It shares the room with
// the table: a smaller island, a narrower aisle.
KitchenRecipe Level5() {
  KitchenRecipe k = Level4();
  k.island = BoxRecipe{{1.0, 1.4}, {0.6, 0.8}, 0.6};
  TableRecipe& table = k.table.emplace();
  table.round_chance = 0.5;
  table.radius = {0.35, 0.45};
  table.rectangle = BoxRecipe{{0.8, 1.2}, {0.6, 0.8}, 0.5};
  table.chairs = 2;
  k.worktop_clutter = Count(4, 6, 4, "not enough worktop clutter");
  k.floor_clutter = Count(1, 2, 1, "no floor clutter");
  return k;
}

// Level 6: galley: north run (with the fridge at the open east end), south
// run, closed at the west end.
KitchenRecipe Level6() {
  KitchenRecipe k;
  k.galley = GalleyRoom{{0.1, 0.5}, {1.20, 1.40}};
  k.walls = "NSW";
  RunRecipe& north = k.runs.emplace_back();
  north.side = 'N';
  north.pieces = {Obj(kBase), Obj(kBase), Obj(kDish), Plain(0.6, 0.9)};
  north.end_piece = kFridge;
  north.wall_cabinets = Count(1, 2);
  RunRecipe& south = k.runs.emplace_back();
  south.side = 'S';
  south.pieces = {Obj(kBase), Obj(kBase), Plain(0.6, 1.2), Plain(0.6, 0.9)};
  south.start.kind = RunStart::Kind::kEndAtCorner;  // at the west wall
  south.wall_cabinets = Count(2, 3);
  k.worktop_clutter = Count(11, 13, 11, "not enough worktop clutter");
  k.floor_clutter = Count(1, 1);
  return k;
}

// ---------------------------------------------------------------- steps
int DrawCount(const CountRecipe& count, Stream& rng) {
  return count.lo == count.hi ? count.lo : rng.Int(count.lo, count.hi);
}

Piece DrawPiece(const PieceRecipe& piece, Stream& rng) {
  if (piece.object) return {*piece.object, 0.0};
  return {std::nullopt, rng.Cm(piece.width.lo, piece.width.hi)};
}

// The run's pieces in laying order.
std::vector<Piece> DrawPieces(const RunRecipe& run, Stream& rng) {
  std::vector<Piece> pieces;
  for (const PieceRecipe& piece : run.pieces) pieces.push_back(DrawPiece(piece, rng));
  for (const auto& [chance, piece] : run.extra_piece) {
    if (rng.Chance(chance)) {
      pieces.push_back(DrawPiece(piece, rng));
      break;
    }
  }
  rng.Shuffle(pieces);
  if (run.end_piece) pieces.push_back({*run.end_piece, 0.0});
  return pieces;
}

// Deepest front (handles included) of a run's pieces.
double RunFront(const std::vector<Piece>& pieces, const ObjectInfos& objects) {
  double f = kCounterDepth;
  for (const auto& [kind, w] : pieces) {
    if (kind) f = std::max(f, objects.at(*kind).closed.max().x());
  }
  return f;
}

// The floor and the walls. A galley is sized by its two runs; other rooms
// by the seed's room draw.
void LayRoom(const KitchenRecipe& recipe, const RoomDraw& room,
             const std::vector<std::vector<Piece>>& pieces, const ObjectInfos& objects,
             KitchenLayout& L) {
  if (!recipe.galley) {
    L.Room(std::round((recipe.base_x + 0.4 * room.rx) * 100) / 100,
           std::round((recipe.base_y + 0.4 * room.ry) * 100) / 100, recipe.walls);
    return;
  }
  Stream& rng = L.rng();
  const double len_n = L.PiecesLength(pieces[0]), len_s = L.PiecesLength(pieces[1]);
  const double Lx = std::max(len_n + FridgeHingeClearance(objects) +
                                 rng.Cm(recipe.galley->slack.lo, recipe.galley->slack.hi),
                             len_s);
  const double gap = rng.Cm(recipe.galley->aisle.lo, recipe.galley->aisle.hi);
  const double Ly =
      std::round((RunFront(pieces[0], objects) + gap + RunFront(pieces[1], objects)) * 1e4) / 1e4;
  L.Room(std::round(Lx * 100) / 100, Ly, recipe.walls);
}

// The span [t0, end] along the wall a laid run offers wall cabinets (its end piece aside).
struct RunSpan {
  double t0 = 0, end = 0;
};

RunSpan LayRun(const RunRecipe& run, const std::vector<Piece>& pieces, const ObjectInfos& objects,
               KitchenLayout& L) {
  const double length = L.PiecesLength(pieces);
  double t0 = 0.0;
  switch (run.start.kind) {
    case RunStart::Kind::kCorner:
      break;
    case RunStart::Kind::kDrawn:
      t0 = L.rng().Cm(run.start.range.lo, run.start.range.hi);
      break;
    case RunStart::Kind::kWithMargin:
      t0 = L.rng().Cm(run.start.margin, L.side(run.side).length - length - run.start.margin);
      break;
    case RunStart::Kind::kEndAtCorner:
      t0 = L.side(run.side).length - length;
      break;
  }
  const double end = L.Run(run.side, t0, pieces);
  if (run.end_piece == kFridge && end + FridgeHingeClearance(objects) > L.side(run.side).length) {
    L.Fail("no room for the fridge door");
  }
  return {t0, t0 + length - (run.end_piece ? L.Width(*run.end_piece) : 0.0)};
}

// The island: a worktop of its own.
void LayIsland(const BoxRecipe& island, KitchenLayout& L) {
  Stream& rng = L.rng();
  // Both draws in one constructor call, as before: C++ leaves their order open, and the committed
  // scenes hold the order this compiler picks (see also FreeStanding, WorktopClutter).
  const Eigen::Vector3d size = Eigen::Vector3d(rng.Cm(island.x.lo, island.x.hi),
                                               rng.Cm(island.y.lo, island.y.hi), kIslandHeight);
  if (!L.FreeStanding("island", size, 0, island.clearance, false, {"island", "counter"})) {
    L.Fail("no room for the island");
  }
  L.AddWorktop(L.last_box());
}

// The table (round or rectangular) with chairs around it; false when it has no room.
bool LayTable(const TableRecipe& table, KitchenLayout& L) {
  Stream& rng = L.rng();
  const double clearance = table.rectangle.clearance;
  bool placed;
  if (rng.Chance(table.round_chance)) {
    const double r = rng.Cm(table.radius.lo, table.radius.hi);
    placed = L.FreeStanding("table", {2 * r, 2 * r, kTableHeight}, r, clearance, true,
                            {"furniture", "table"});
  } else {
    placed = L.FreeStanding("table",
                            {rng.Cm(table.rectangle.x.lo, table.rectangle.x.hi),
                             rng.Cm(table.rectangle.y.lo, table.rectangle.y.hi), kTableHeight},
                            0, clearance, true, {"furniture", "table"});
  }
  if (!placed) {
    L.Fail("no room for the table");
    return false;
  }
  Eigen::AlignedBox3d top = L.last_box();
  // Inset 0.3 of the half-size: the square inscribed in a round top has half-side r/√2 ≈ 0.71 r.
  top.min().head<2>() += 0.3 * top.sizes().head<2>() / 2;
  top.max().head<2>() -= 0.3 * top.sizes().head<2>() / 2;
  L.Chairs(table.chairs);
  L.AddWorktop(top);
  return true;
}

}  // namespace

const KitchenRecipe& KitchenRecipeOf(int level) {
  static const std::vector<KitchenRecipe>* const kRecipes =
      new std::vector<KitchenRecipe>{Level1(), Level2(), Level3(), Level4(), Level5(), Level6()};
  return kRecipes->at(level - kMinKitchenLevel);
}

void BuildKitchen(const KitchenRecipe& recipe, const RoomDraw& room, const ObjectInfos& objects,
                  KitchenLayout& L) {
  Stream& rng = L.rng();
  // The runs' pieces come first: a galley's room is sized by them.
  std::vector<std::vector<Piece>> pieces;
  for (const RunRecipe& run : recipe.runs) pieces.push_back(DrawPieces(run, rng));
  LayRoom(recipe, room, pieces, objects, L);
  std::vector<RunSpan> spans;
  for (size_t i = 0; i < recipe.runs.size(); ++i)
    spans.push_back(LayRun(recipe.runs[i], pieces[i], objects, L));
  if (!L.TaskWallCabinet(recipe.runs[0].side, spans[0].t0, spans[0].end))
    L.Fail("no spot for the task wall cabinet");
  for (size_t i = 0; i < recipe.runs.size(); ++i) {
    const CountRecipe& cabinets = recipe.runs[i].wall_cabinets;
    if (cabinets.hi == 0) continue;
    const int count = DrawCount(cabinets, rng);
    if (L.WallCabinets(recipe.runs[i].side, spans[i].t0, spans[i].end, count) < cabinets.min) {
      L.Fail(cabinets.too_few);
    }
  }
  for (const RunRecipe& run : recipe.late_runs) {
    const std::vector<Piece> late = DrawPieces(run, rng);
    LayRun(run, late, objects, L);
  }
  L.ApproachRegions();
  if (recipe.island) LayIsland(*recipe.island, L);
  if (recipe.table && !LayTable(*recipe.table, L)) return;
  if (const auto& clutter = recipe.worktop_clutter;
      clutter && L.WorktopClutter(DrawCount(*clutter, rng)) < clutter->min) {
    L.Fail(clutter->too_few);
  }
  if (const auto& clutter = recipe.floor_clutter;
      clutter && L.FloorClutter(DrawCount(*clutter, rng)) < clutter->min) {
    L.Fail(clutter->too_few);
  }
}

}  // namespace automoma::scenegen_internal
