#include "pqMaterialDeformGUITesting.h"

#include "pqActiveObjects.h"
#include "pqApplicationCore.h"
#include "pqCoreTestUtility.h"
#include "pqCoreUtilities.h"
#include "pqHandlePropertyWidget.h"
#include "pqPipelineSource.h"
#include "pqProxyWidget.h"
#include "pqServerManagerObserver.h"
#include "pqView.h"

#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QMainWindow>
#include <QScreen>
#include <QScrollArea>
#include <QStatusBar>
#include <QImage>
#include <QPixmap>
#include <QTimer>
#include <QWidget>

#include <cmath>
#include <cstdlib>
#include <iostream>

namespace
{
QString env(const char* name)
{
  const char* v = std::getenv(name);
  return v ? QString::fromLocal8Bit(v) : QString();
}

void settle()
{
  for (int i = 0; i < 20; ++i)
  {
    QApplication::processEvents();
  }
}
} // namespace

pqMaterialDeformGUITesting::pqMaterialDeformGUITesting(QObject* parent)
  : QObject(parent)
{
}

pqMaterialDeformGUITesting::~pqMaterialDeformGUITesting() = default;

void pqMaterialDeformGUITesting::startup()
{
  if (env("MATERIALDEFORM_GUI_PANEL_BASELINE").isEmpty() || !pqApplicationCore::instance())
  {
    return;
  }
  QObject::connect(pqApplicationCore::instance()->getServerManagerObserver(),
    static_cast<void (pqServerManagerObserver::*)(const QString&, const QString&, vtkSMProxy*)>(
      &pqServerManagerObserver::proxyRegistered),
    this,
    &pqMaterialDeformGUITesting::onProxyRegistered);
}

void pqMaterialDeformGUITesting::shutdown() {}

void pqMaterialDeformGUITesting::onProxyRegistered(const QString& group, const QString&, vtkSMProxy*)
{
  if (group == "materialdeform_gui_testing")
  {
    // The script is still running: a timer fires once it has returned to the event loop.
    QTimer::singleShot(500, this, &pqMaterialDeformGUITesting::snapshot);
  }
}

void pqMaterialDeformGUITesting::snapshot()
{
  bool ok = false;
  auto* main = qobject_cast<QMainWindow*>(pqCoreUtilities::mainWidget());
  pqPipelineSource* active = pqActiveObjects::instance().activeSource();
  pqProxyWidget* panel = nullptr;
  if (main && active)
  {
    for (pqProxyWidget* w : main->findChildren<pqProxyWidget*>())
    {
      if (w->proxy() == active->getProxy() && w->isVisible())
      {
        panel = w;
      }
    }
  }
  if (!panel)
  {
    std::cerr << "GUI-PANEL: no visible properties panel for the active source\n";
  }
  else
  {
    // A fixed layout: the window at the screen's origin, the properties dock 460 pixels wide,
    // the panel scrolled so that the drag handle's group is in view, the view re-rendered.
    main->move(0, 0);
    main->resize(1280, 1000);
    QWidget* dock = panel;
    while (dock && !qobject_cast<QDockWidget*>(dock))
    {
      dock = dock->parentWidget();
    }
    if (dock)
    {
      main->resizeDocks({ static_cast<QDockWidget*>(dock) }, { 460 }, Qt::Horizontal);
    }
    // ParaView 5.13 (Debian 13) opens its floating Output Messages dock on every new message,
    // also on the errors this session provokes on purpose (bad DragAnchor indices), and one can
    // still arrive while the capture settles (a run had the dock reopen over the panel): the
    // dock is kept off the screen from now on. 5.11 does not open it. Not part of the capture.
    for (QDockWidget* messages : main->findChildren<QDockWidget*>())
    {
      if (messages->windowTitle() == QLatin1String("Output Messages"))
      {
        messages->hide();
        messages->setAttribute(Qt::WA_DontShowOnScreen, true);
      }
    }
    settle();
    for (pqHandlePropertyWidget* handle : panel->findChildren<pqHandlePropertyWidget*>())
    {
      QWidget* area = handle->parentWidget();
      while (area && !qobject_cast<QScrollArea*>(area))
      {
        area = area->parentWidget();
      }
      if (handle->isVisible() && area)
      {
        static_cast<QScrollArea*>(area)->ensureWidgetVisible(handle, 0, 200);
      }
    }
    if (pqView* view = pqActiveObjects::instance().activeView())
    {
      view->forceRender();
    }
    settle();
    // The screen's pixels (what a user sees): QWidget::grab() leaves pqDoubleLineEdit's text
    // and the OpenGL view out.
    const QString dir =
      env("MATERIALDEFORM_GUI_PANEL_OUTPUT").isEmpty() ? QDir::currentPath() : env("MATERIALDEFORM_GUI_PANEL_OUTPUT");
    const QString shot = QDir(dir).filePath("TestGUIPanel.png");
    // The status bar (memory use) changes from run to run: left out.
    const int height = main->statusBar() ? main->statusBar()->geometry().top() : main->height();
    const QImage image = main->screen()
                           ->grabWindow(main->winId(), 0, 0, main->width(), height)
                           .toImage()
                           .convertToFormat(QImage::Format_RGB888);
    if (image.isNull() || !image.save(shot))
    {
      std::cerr << "GUI-PANEL: cannot grab the window into " << shot.toStdString() << "\n";
    }
    else
    {
      const double threshold = env("MATERIALDEFORM_GUI_PANEL_THRESHOLD").isEmpty()
                                 ? 15.0
                                 : env("MATERIALDEFORM_GUI_PANEL_THRESHOLD").toDouble();
      std::cout << "GUI-PANEL: " << shot.toStdString() << " (" << image.width() << " x " << image.height() << ")\n";
      // vtkTesting's metric forgives small shifts and sparse changes (a missing handle cross,
      // 25 pixels, scores 0): also count the pixels that differ by more than 32 in a channel.
      const bool similar =
        pqCoreTestUtility::CompareImage(shot, env("MATERIALDEFORM_GUI_PANEL_BASELINE"), threshold, std::cerr, dir);
      const QImage baseline = QImage(env("MATERIALDEFORM_GUI_PANEL_BASELINE")).convertToFormat(QImage::Format_RGB888);
      const int maxPixels =
        env("MATERIALDEFORM_GUI_PANEL_MAX_PIXELS").isEmpty() ? 10 : env("MATERIALDEFORM_GUI_PANEL_MAX_PIXELS").toInt();
      long differing = -1;
      if (baseline.size() == image.size())
      {
        differing = 0;
        for (int y = 0; y < image.height(); ++y)
        {
          for (int x = 0; x < image.width(); ++x)
          {
            const QRgb p = image.pixel(x, y), q = baseline.pixel(x, y);
            differing += std::abs(qRed(p) - qRed(q)) > 32 || std::abs(qGreen(p) - qGreen(q)) > 32 ||
                         std::abs(qBlue(p) - qBlue(q)) > 32;
          }
        }
      }
      std::cout << "GUI-PANEL: vtkTesting " << (similar ? "passed" : "failed") << " (threshold " << threshold
                << "); pixels differing by > 32: " << differing << " (at most " << maxPixels
                << " allowed; -1: the sizes differ)\n";
      ok = similar && differing >= 0 && differing <= maxPixels;
    }
  }
  std::cout << (ok ? "GUI-PANEL-OK" : "GUI-PANEL-FAILED") << std::endl;
  QApplication::exit(ok ? 0 : 1);
}
