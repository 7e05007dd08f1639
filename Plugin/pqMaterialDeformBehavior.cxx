#include "pqMaterialDeformBehavior.h"

#include "Transforms.h" // mdcore: Euler ZXY <-> axis-angle, shared with vtkMaterialDeform

#include "pqApplicationCore.h"
#include "pqPipelineSource.h"
#include "pqServerManagerModel.h"
#include "vtkCommand.h"
#include "vtkPVDataInformation.h"
#include "vtkSMDoubleVectorProperty.h"
#include "vtkSMInputProperty.h"
#include "vtkSMIntVectorProperty.h"
#include "vtkSMSourceProxy.h"
#include "vtkSmartPointer.h"

#include <QTimer>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace
{
using Vec3 = std::array<double, 3>;

bool isDeformProxy(vtkSMProxy* proxy)
{
  const char* group = proxy ? proxy->GetXMLGroup() : nullptr;
  const char* name = proxy ? proxy->GetXMLName() : nullptr;
  return group && name && std::string(group) == "filters" &&
         (std::string(name) == "MaterialDeform" || std::string(name) == "AnisotropicDeform");
}

bool allFinite(const double* v, int n)
{
  return std::all_of(v, v + n, [](double x) { return std::isfinite(x); });
}
} // namespace

//-----------------------------------------------------------------------------
class pqMaterialDeformBehavior::SourceTracker : public QObject
{
public:
  SourceTracker(pqPipelineSource* source)
    : QObject(source)
    , Source(source)
    , Proxy(source->getProxy())
  {
    this->DragAnchor = this->intValue("DragAnchor");
    this->ActiveAnchor = this->intValue("ActiveAnchor");
    // A source created with a drag anchor and the default target (Python keywords, not a
    // state file with a dragged target): correct the target once after the first execution.
    this->PendingDragCorrection = this->DragAnchor >= 0 && this->targetIsDefault();
    for (const char* name :
      { "DragAnchor", "ActiveAnchor", "ActiveAnchorRotation", "ActiveAnchorScale", "ActiveAnchorPosition" })
    {
      if (vtkSMProperty* p = this->Proxy->GetProperty(name))
      {
        this->Observed.push_back(p);
        this->Tags.push_back(p->AddObserver(vtkCommand::ModifiedEvent, this, &SourceTracker::onPropertyModified));
      }
    }
    // (dataUpdated is also the name of a private slot: pick the signal.)
    QObject::connect(source,
      static_cast<void (pqPipelineSource::*)(pqPipelineSource*)>(&pqPipelineSource::dataUpdated),
      this,
      [this](pqPipelineSource*) { this->onDataUpdated(); });
  }

  ~SourceTracker() override
  {
    for (std::size_t i = 0; i < this->Observed.size(); ++i)
    {
      this->Observed[i]->RemoveObserver(this->Tags[i]);
    }
  }

private:
  int intValue(const char* name) const
  {
    auto* p = vtkSMIntVectorProperty::SafeDownCast(this->Proxy->GetProperty(name));
    return p && p->GetNumberOfElements() > 0 ? p->GetElement(0) : -1;
  }

  vtkSMDoubleVectorProperty* doubles(const char* name) const
  {
    return vtkSMDoubleVectorProperty::SafeDownCast(this->Proxy->GetProperty(name));
  }

  /// TargetPosition still at its XML default or at its BoundsDomain default (the input's centre).
  bool targetIsDefault() const
  {
    vtkSMDoubleVectorProperty* target = this->doubles("TargetPosition");
    if (!target || target->GetNumberOfElements() != 3)
    {
      return false;
    }
    if (target->IsValueDefault())
    {
      return true;
    }
    auto* input = vtkSMInputProperty::SafeDownCast(this->Proxy->GetProperty("Input"));
    auto* producer =
      input && input->GetNumberOfProxies() > 0 ? vtkSMSourceProxy::SafeDownCast(input->GetProxy(0)) : nullptr;
    if (!producer)
    {
      return false;
    }
    const double* b = producer->GetDataInformation(input->GetOutputPortForConnection(0))->GetBounds();
    for (int i = 0; i < 3; ++i)
    {
      const double mid = 0.5 * (b[2 * i] + b[2 * i + 1]);
      if (std::abs(target->GetElement(i) - mid) > 1e-12 * (1.0 + std::abs(mid)))
      {
        return false;
      }
    }
    return true;
  }

  /// An anchor index the behaviour must not act on: beyond the anchors of the last execution
  /// (the server reports it), or, before any execution, absurdly large (the tables would grow
  /// to it).
  bool beyondAnchors(int k) const
  {
    return this->Centroids.empty() ? k >= 100000 : 3 * static_cast<std::size_t>(k) >= this->Centroids.size();
  }

  /// AnchorCentroids of the last execution (pulled from the server after each update).
  bool knownCentroid(int anchor, Vec3& c) const
  {
    if (anchor < 0 || 3 * static_cast<std::size_t>(anchor) + 3 > this->Centroids.size())
    {
      return false;
    }
    std::copy_n(this->Centroids.begin() + 3 * anchor, 3, c.begin());
    return allFinite(c.data(), 3);
  }

  void setTarget(const Vec3& c)
  {
    if (vtkSMDoubleVectorProperty* target = this->doubles("TargetPosition"))
    {
      target->SetElements(c.data(), 3);
    }
    this->DragCentroid = c;
    this->HaveDragCentroid = true;
  }

  void onPropertyModified(vtkObject* caller, unsigned long, void*)
  {
    if (this->Busy)
    {
      return; // our own writes
    }
    this->Busy = true;
    vtkSMProperty* p = vtkSMProperty::SafeDownCast(caller);
    if (p == this->Proxy->GetProperty("DragAnchor"))
    {
      this->onDragAnchorModified();
    }
    else if (p == this->Proxy->GetProperty("ActiveAnchor"))
    {
      this->onActiveAnchorModified();
    }
    else
    {
      this->writeTablesFromBox();
    }
    this->Busy = false;
  }

  void onDragAnchorModified()
  {
    const int k = this->intValue("DragAnchor");
    if (k == this->DragAnchor)
    {
      return;
    }
    this->DragAnchor = k;
    this->HaveDragCentroid = false;
    this->PendingDragCorrection = false;
    if (k < 0)
    {
      return;
    }
    Vec3 c;
    if (this->knownCentroid(k, c))
    {
      this->setTarget(c); // before Apply: the handle jumps to the anchor now
    }
    else
    {
      this->PendingDragCorrection = true; // anchors not known yet: after the next execution
    }
  }

  void onDataUpdated()
  {
    vtkSMProperty* info = this->Proxy->GetProperty("AnchorCentroids");
    if (!info)
    {
      return;
    }
    this->Proxy->UpdatePropertyInformation(info);
    auto* centroids = vtkSMDoubleVectorProperty::SafeDownCast(info);
    if (centroids->GetNumberOfElements() == 0)
    {
      return; // a failed execution: keep what the last one that found anchors said
    }
    this->Centroids.assign(centroids->GetElements(), centroids->GetElements() + centroids->GetNumberOfElements());
    const int k = this->intValue("DragAnchor");
    Vec3 c;
    if (k != this->DragAnchor || !this->knownCentroid(k, c))
    {
      return; // dragging off, a DragAnchor change not seen yet, or beyond the anchors (server error)
    }
    const bool moved = this->HaveDragCentroid &&
                       std::sqrt(std::pow(c[0] - this->DragCentroid[0], 2) + std::pow(c[1] - this->DragCentroid[1], 2) +
                                 std::pow(c[2] - this->DragCentroid[2], 2)) >
                         1e-12 * (1.0 + std::abs(c[0]) + std::abs(c[1]) + std::abs(c[2]));
    if (!this->PendingDragCorrection && !moved)
    {
      this->DragCentroid = c;
      this->HaveDragCentroid = true;
      return;
    }
    // The one-off correction: the execution just done used the old target. Push only
    // TargetPosition now (other unapplied edits stay unapplied; an explicit UpdatePipeline uses
    // it). We are inside vtkSMProxy::PostUpdateData, which clears the representations' dirty
    // flags after this handler: mark them dirty again once this update is over, then re-render.
    this->PendingDragCorrection = false;
    this->Busy = true;
    this->setTarget(c);
    this->Busy = false;
    this->Proxy->UpdateProperty("TargetPosition");
    QPointer<pqPipelineSource> source = this->Source;
    vtkSmartPointer<vtkSMProxy> proxy = this->Proxy;
    QTimer::singleShot(0,
      this,
      [source, proxy]()
      {
        if (source)
        {
          // (the source itself is still dirty from the push: MarkDirty on it would stop there)
          for (unsigned int i = 0; i < proxy->GetNumberOfConsumers(); ++i)
          {
            proxy->GetConsumerProxy(i)->MarkDirty(proxy);
          }
          source->renderAllViews();
        }
      });
  }

  void onActiveAnchorModified()
  {
    const int k = this->intValue("ActiveAnchor");
    if (k == this->ActiveAnchor)
    {
      return;
    }
    this->ActiveAnchor = k;
    if (k < 0 || this->beyondAnchors(k))
    {
      return;
    }
    // Start the box where the anchor is: table entry k (identity when the table is shorter).
    Vec3 axis = { 0, 0, 1 }, translation = { 0, 0, 0 };
    double angle = 0.0, scale = 1.0;
    vtkSMDoubleVectorProperty* rotations = this->doubles("AnchorRotations");
    vtkSMDoubleVectorProperty* scales = this->doubles("AnchorScales");
    vtkSMDoubleVectorProperty* translations = this->doubles("AnchorTranslations");
    if (rotations && rotations->GetNumberOfElements() >= 4 * static_cast<unsigned int>(k) + 4)
    {
      for (int i = 0; i < 3; ++i)
      {
        axis[i] = rotations->GetElement(4 * k + i);
      }
      angle = rotations->GetElement(4 * k + 3);
    }
    if (scales && scales->GetNumberOfElements() >= static_cast<unsigned int>(k) + 1)
    {
      scale = scales->GetElement(k);
    }
    if (translations && translations->GetNumberOfElements() >= 3 * static_cast<unsigned int>(k) + 3)
    {
      for (int i = 0; i < 3; ++i)
      {
        translation[i] = translations->GetElement(3 * k + i);
      }
    }
    const Eigen::Vector3d euler =
      mdcore::euler_zxy_degrees_from_axis_angle(Eigen::Vector3d(axis[0], axis[1], axis[2]), angle);
    if (vtkSMDoubleVectorProperty* p = this->doubles("ActiveAnchorRotation"); p && euler.allFinite())
    {
      p->SetElements(euler.data(), 3);
    }
    if (vtkSMDoubleVectorProperty* p = this->doubles("ActiveAnchorScale"); p && std::isfinite(scale) && scale > 0)
    {
      const double s[3] = { scale, scale, scale };
      p->SetElements(s, 3);
    }
    if (vtkSMDoubleVectorProperty* p = this->doubles("ActiveAnchorPosition"); p && allFinite(translation.data(), 3))
    {
      p->SetElements(translation.data(), 3);
    }
  }

  /// Table entry k := the box (ActiveAnchor = k >= 0); tables shorter than k + 1 grow with
  /// identity entries.
  void writeTablesFromBox()
  {
    const int k = this->intValue("ActiveAnchor");
    vtkSMDoubleVectorProperty* rotation = this->doubles("ActiveAnchorRotation");
    vtkSMDoubleVectorProperty* scale = this->doubles("ActiveAnchorScale");
    vtkSMDoubleVectorProperty* position = this->doubles("ActiveAnchorPosition");
    if (k < 0 || this->beyondAnchors(k) || !rotation || !scale || !position || rotation->GetNumberOfElements() != 3 ||
        scale->GetNumberOfElements() != 3 || position->GetNumberOfElements() != 3)
    {
      return;
    }
    const double* e = rotation->GetElements();
    const double* sc = scale->GetElements();
    const double* t = position->GetElements();
    const double product = sc[0] * sc[1] * sc[2];
    if (!allFinite(e, 3) || !allFinite(t, 3) || !(sc[0] > 0 && sc[1] > 0 && sc[2] > 0) || !std::isfinite(product))
    {
      return; // the server reports the invalid box
    }
    const mdcore::AxisAngleDegrees r = mdcore::axis_angle_from_euler_zxy_degrees(Eigen::Vector3d(e[0], e[1], e[2]));
    const double rotationEntry[4] = { r.axis[0], r.axis[1], r.axis[2], r.angleDegrees };
    const double scaleEntry[1] = { std::cbrt(product) };
    writeEntry(this->doubles("AnchorRotations"), k, rotationEntry, { 0, 0, 1, 0 });
    writeEntry(this->doubles("AnchorScales"), k, scaleEntry, { 1 });
    writeEntry(this->doubles("AnchorTranslations"), k, t, { 0, 0, 0 });
  }

  static void writeEntry(vtkSMDoubleVectorProperty* table,
    int k,
    const double* entry,
    const std::vector<double>& identity)
  {
    if (!table)
    {
      return;
    }
    const std::size_t width = identity.size();
    std::vector<double> values(table->GetElements(), table->GetElements() + table->GetNumberOfElements());
    values.resize(values.size() - values.size() % width); // drop a partial row
    while (values.size() < width * (k + 1))
    {
      values.insert(values.end(), identity.begin(), identity.end());
    }
    std::copy_n(entry, width, values.begin() + width * k);
    table->SetElements(values.data(), static_cast<unsigned int>(values.size()));
  }

  QPointer<pqPipelineSource> Source;
  vtkSmartPointer<vtkSMProxy> Proxy; // keeps the observed properties alive until we detach
  std::vector<vtkSmartPointer<vtkSMProperty>> Observed;
  std::vector<unsigned long> Tags;
  std::vector<double> Centroids; // AnchorCentroids of the last execution that found anchors
  int DragAnchor = -1;           // the last DragAnchor value seen
  int ActiveAnchor = -1;         // the last ActiveAnchor value seen
  bool PendingDragCorrection = false;
  bool HaveDragCentroid = false;
  Vec3 DragCentroid = { 0, 0, 0 }; // the drag anchor's centroid the handle was last put at or seen
  bool Busy = false;
};

//-----------------------------------------------------------------------------
pqMaterialDeformBehavior::pqMaterialDeformBehavior(QObject* parent)
  : QObject(parent)
{
}

pqMaterialDeformBehavior::~pqMaterialDeformBehavior()
{
  this->shutdown();
}

void pqMaterialDeformBehavior::startup()
{
  pqServerManagerModel* model =
    pqApplicationCore::instance() ? pqApplicationCore::instance()->getServerManagerModel() : nullptr;
  if (!model)
  {
    return;
  }
  QObject::connect(model, &pqServerManagerModel::sourceAdded, this, &pqMaterialDeformBehavior::onSourceAdded);
  for (pqPipelineSource* source : model->findItems<pqPipelineSource*>())
  {
    this->onSourceAdded(source); // sources made before the plugin was loaded
  }
}

void pqMaterialDeformBehavior::shutdown()
{
  if (pqApplicationCore::instance())
  {
    QObject::disconnect(pqApplicationCore::instance()->getServerManagerModel(), nullptr, this, nullptr);
  }
  for (const QPointer<SourceTracker>& tracker : this->Trackers)
  {
    delete tracker.data(); // the plugin's code goes with the plugin, not with the sources
  }
  this->Trackers.clear();
}

void pqMaterialDeformBehavior::onSourceAdded(pqPipelineSource* source)
{
  if (source && isDeformProxy(source->getProxy()))
  {
    this->Trackers.removeAll(nullptr); // trackers of deleted sources (they die with them)
    this->Trackers.push_back(new SourceTracker(source));
  }
}
