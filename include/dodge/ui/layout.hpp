/** Where the arena, the status line and the (future) debug pane go on a terminal of any size. */
#pragma once

#include "dodge/ui/frame_buffer.hpp"

namespace dodge::ui {

/** Rows of the status line at the top of the screen. */
inline constexpr int kStatusRows = 2;
/** Narrowest status line we accept: the score, the clock and the mode must fit. */
inline constexpr int kMinStatusWidth = 32;
/** Smallest debug pane worth showing beside the arena (columns) or below it (rows). */
inline constexpr int kPaneMinWidth = 24;
inline constexpr int kPaneMinHeight = 8;
/** Blank columns between the arena and a pane beside it. */
inline constexpr int kPaneGap = 1;

/**
 * The screen's rectangles. Invariants when `fits`: status, arena and pane lie inside the
 * terminal and do not overlap; the arena rectangle includes its walls ((arenaW + 2) * cellWidth
 * columns, arenaH + 2 rows). When the terminal is too small, `fits` is false and only the
 * minimum size is meaningful (the caller shows "terminal too small").
 */
struct Layout {
    bool fits = false;
    int minWidth = 0; ///< smallest terminal that shows the game (one column per cell, no pane)
    int minHeight = 0;
    int cellWidth = 1; ///< terminal columns per arena cell: 2 looks square, 1 when short of room
    Rect status;       ///< kStatusRows rows, full width, at the top
    Rect arena;        ///< below the status line; centred when there is no pane
    Rect pane;         ///< beside the arena (preferred) or below it; empty when not wanted/no room
};

/**
 * Lay out a terminal of termW x termH for an arena of arenaW x arenaH interior cells (walls
 * excluded, as in core::GameConfig). Priorities when room runs short: the game first, then square
 * cells (two columns per cell whenever they fit), then the pane (beside the arena, else below
 * it, else dropped). For the default 25 x 15 arena an 80 x 24 terminal gets square cells and a
 * 25-column pane beside the arena.
 */
Layout computeLayout(int termW, int termH, int arenaW, int arenaH, bool paneWanted);

} // namespace dodge::ui
