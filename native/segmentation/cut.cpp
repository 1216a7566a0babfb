// The Live-wire baseline of the paper's Table 1: every curve point becomes a vertex.
#include "segmentation/embedding.h"

namespace lwr::segmentation_detail {

void cut(Embedding& emb, const std::vector<Curve>& curves, const std::vector<Polyline>& lines) {
    EdgePointInserter inserter;
    for (int c = 0; c < static_cast<int>(curves.size()); ++c) {
        for (int i = 0; i < static_cast<int>(curves[c].points.size()); ++i) {
            const CurvePoint& p = curves[c].points[i];
            if (p.on_vertex()) {
                emb.put_on_curve(p.vertex, c, i, true);
                continue;
            }
            const auto place = inserter.locate(emb.mesh, p.edge_v0, p.edge_v1, p.t);
            int v = place.vertex;
            if (v < 0 && place.edge >= 0) {
                v = emb.split(place.edge, lines[c].p[i]);
                inserter.record(p.edge_v0, p.edge_v1, p.t, v);
            }
            if (v >= 0) emb.put_on_curve(v, c, i, false);
        }
        emb.report(0.5 * (c + 1) / curves.size());
    }
    // Consecutive insertions are mostly joined by the splits already; connect does the rest.
    emb.connect_chains(lines, 0.5, 1.0);
}

}  // namespace lwr::segmentation_detail
