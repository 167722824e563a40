// computeLayout: arena, status line and debug pane rectangles for any terminal size.
#include "dodge/ui/layout.hpp"

#include <algorithm>

namespace dodge::ui {

Layout computeLayout(int termW, int termH, int arenaW, int arenaH, bool paneWanted) {
    Layout l;
    const int cellsW = std::max(arenaW, 0) + 2;
    const int rows = std::max(arenaH, 0) + 2;
    l.minWidth = std::max(cellsW, kMinStatusWidth);
    l.minHeight = rows + kStatusRows;
    if (termW < l.minWidth || termH < l.minHeight) {
        return l;
    }
    l.fits = true;
    l.status = {0, 0, termW, kStatusRows};
    const int top = kStatusRows;
    const int below = termH - top - rows; // rows left under the arena

    // Square cells come before the pane: when the pane does not fit beside or below the arena
    // at this cell width, it is dropped (the caller may still overlay it).
    l.cellWidth = cellsW * 2 <= termW ? 2 : 1;
    const int w = cellsW * l.cellWidth;
    if (paneWanted && termW - w - kPaneGap >= kPaneMinWidth) {
        l.arena = {0, top, w, rows};
        l.pane = {w + kPaneGap, top, termW - w - kPaneGap, termH - top};
        return l;
    }
    l.arena = {(termW - w) / 2, top, w, rows};
    if (paneWanted && below >= kPaneMinHeight) {
        l.pane = {0, top + rows, termW, below};
    }
    return l;
}

} // namespace dodge::ui
