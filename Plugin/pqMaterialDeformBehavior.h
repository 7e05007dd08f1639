/**
 * @class   pqMaterialDeformBehavior
 * @brief   client-side GUI glue for MaterialDeform's 3D widgets (handle and box)
 *
 * Started by the plugin (paraview_plugin_add_auto_start) in the `paraview` GUI only; pvpython
 * and pvbatch never instantiate it. It watches pqServerManagerModel for MaterialDeform and
 * AnisotropicDeform sources and, for each, observes client-side property changes:
 *
 * - Drag handle. When DragAnchor changes to k >= 0, TargetPosition (the InteractiveHandle
 *   widget) is set to anchor k's rest centroid, so that the drag starts from no deformation:
 *   at once from AnchorCentroids of the last execution when it has entry k (the handle moves
 *   before Apply), otherwise once after the next execution (pqPipelineSource::dataUpdated:
 *   TargetPosition is set and pushed, and the views re-render; the one-off correction). The
 *   handle is also moved when the drag anchor's centroid changes between executions (new
 *   anchors). Nothing else moves it: dragging the handle is never undone.
 * - Active anchor box. When ActiveAnchorRotation/Scale/Position change and ActiveAnchor = k >= 0,
 *   the equivalent entry k is written into AnchorRotations (axis-angle), AnchorScales
 *   (geometric mean of the box's scale) and AnchorTranslations (shorter tables grow with identity
 *   entries), so the panel's tables, traces and states show what the server uses. When
 *   ActiveAnchor changes to k, the box is initialised from the tables' entry k.
 *
 * Invalid values (an anchor index beyond the anchors, non-finite or non-positive box values)
 * make it do nothing; the server reports those errors.
 */
#ifndef pqMaterialDeformBehavior_h
#define pqMaterialDeformBehavior_h

#include <QList>
#include <QObject>
#include <QPointer>

class pqPipelineSource;

class pqMaterialDeformBehavior : public QObject
{
  Q_OBJECT

public:
  pqMaterialDeformBehavior(QObject* parent = nullptr);
  ~pqMaterialDeformBehavior() override;

  /// Called by the generated pqAutoStartInterface implementation.
  void startup();
  void shutdown();

  class SourceTracker; // one per MaterialDeform / AnisotropicDeform source

private Q_SLOTS:
  void onSourceAdded(pqPipelineSource* source);

private: // NOLINT(readability-redundant-access-specifiers)
  QList<QPointer<SourceTracker>> Trackers;
};

#endif
