/**
 * @class   pqMaterialDeformGUITesting
 * @brief   test helper: captures the properties panel and compares it with a baseline
 *
 * Active only when MATERIALDEFORM_GUI_PANEL_BASELINE names a PNG baseline. When a proxy is
 * registered in the group "materialdeform_gui_testing" (the test script's last step; the
 * active source and its panel stay as they are), it waits for the script to return, lays the
 * window out (1280 x 1000, properties dock 460 wide, the panel scrolled to the drag handle's
 * group), grabs the main window's pixels from the screen (panel and render view with the
 * handle) into $MATERIALDEFORM_GUI_PANEL_OUTPUT/TestGUIPanel.png, compares it with the baseline (vtkTesting,
 * threshold MATERIALDEFORM_GUI_PANEL_THRESHOLD, default 15) and counts the pixels that differ by
 * more than 32 in a channel (at most MATERIALDEFORM_GUI_PANEL_MAX_PIXELS, default 10: the handle's
 * cross alone is 25 pixels), prints GUI-PANEL-OK or GUI-PANEL-FAILED and quits the application
 * with 0 or 1.
 */
#ifndef pqMaterialDeformGUITesting_h
#define pqMaterialDeformGUITesting_h

#include <QObject>

class vtkSMProxy;

class pqMaterialDeformGUITesting : public QObject
{
  Q_OBJECT

public:
  pqMaterialDeformGUITesting(QObject* parent = nullptr);
  ~pqMaterialDeformGUITesting() override;
  void startup();
  void shutdown();

private Q_SLOTS:
  void onProxyRegistered(const QString& group, const QString& name, vtkSMProxy* proxy);
  void snapshot();
};

#endif
