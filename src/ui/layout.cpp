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
    const int below = termH - top - rows;  // rows left under the arena

    // Try (cell width, pane placement) in order of preference; the first that fits wins.
    struct Option {
        int cw;
        bool beside;
    };
    if (paneWanted) {
        for (const Option o : {Option{2, true}, Option{2, false}, Option{1, true}, Option{1, false}}) {
            const int w = cellsW * o.cw;
            if (w > termW) {
                continue;
            }
            if (o.beside && termW - w - kPaneGap >= kPaneMinWidth) {
                l.cellWidth = o.cw;
                l.arena = {0, top, w, rows};
                l.pane = {w + kPaneGap, top, termW - w - kPaneGap, termH - top};
                return l;
            }
            if (!o.beside && below >= kPaneMinHeight) {
                l.cellWidth = o.cw;
                l.arena = {(termW - w) / 2, top, w, rows};
                l.pane = {0, top + rows, termW, below};
                return l;
            }
        }
    }
    l.cellWidth = cellsW * 2 <= termW ? 2 : 1;
    const int w = cellsW * l.cellWidth;
    l.arena = {(termW - w) / 2, top, w, rows};
    return l;
}

} // namespace dodge::ui
