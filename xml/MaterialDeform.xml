<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="MaterialDeform" class="vtkMaterialDeform" label="Material Deform">
      <Documentation short_help="Material-aware deformation of a triangle mesh from anchor patches."
                     long_help="Deforms a triangle mesh from a few anchor patches so that stiff parts stay rigid and flexible parts absorb the bending and shearing (Popa, Julius and Sheffer, Interactive and Linear Material Aware Deformations).">
        Step 1 blends the anchors' rotations and scales over the faces with a bending-stiffness weighted
        Laplacian on the faces' dual graph (in the log domain); step 2 solves the vertex positions by a
        shear-stiffness weighted least-squares fit of the faces' deformation gradients. Both systems are
        factored once per anchor selection: changing only AnchorRotations, AnchorScales or
        AnchorTranslations is a blend plus one back-substitution. Output: the input with deformed
        points, all its arrays, cell data AnchorId (-1 for free cells) and optionally cell data
        BlendWeights (one component per anchor).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <InputArrayDomain name="scalar_arrays" attribute_type="any" number_of_components="1" optional="1"/>
        <InputArrayDomain name="bending_arrays" attribute_type="any" optional="1"/>
        <InputArrayDomain name="cell_arrays" attribute_type="cell" number_of_components="1" optional="1"/>
        <Documentation>The triangle mesh to deform (polygons and strips are triangulated internally).</Documentation>
      </InputProperty>
      <InputProperty name="Selection" command="SetInputConnection" port_index="1" panel_visibility="default">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkSelection"/>
        </DataTypeDomain>
        <Hints>
          <SelectionInput/>
        </Hints>
        <Documentation>
          The anchor cells. Any selection works (ids, points, frustum, blocks...); it is converted to cells,
          and a point selection selects the faces whose three points are all selected. The faces of each
          selection node are split into edge-connected components. Numbering rule: anchors are numbered by
          selection node order and, within a node, by increasing smallest cell id. So one ID selection with
          far-apart ids gives one anchor per patch, and selections added with Ctrl in the GUI give one anchor
          each, in the order they were added. Without a selection, the cell array named by AnchorIdArray
          gives the anchors.
        </Documentation>
      </InputProperty>
      <InputProperty name="RegionOfInterest" command="SetInputConnection" port_index="2"
          panel_visibility="advanced">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkSelection"/>
        </DataTypeDomain>
        <Documentation>
          Optional: the cells to deform. Any selection, converted to cells like the anchors (the union of
          its nodes). Only these faces are solved (preparation and updates cost in proportion to the
          region, not the mesh); the region's boundary points (those also on faces outside it) and
          everything outside keep their rest positions exactly. Anchors outside the region are ignored
          (warning).
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="AnchorRotations" command="SetAnchorRotation"
          clean_command="RemoveAllAnchorRotations" set_number_command="SetNumberOfAnchorRotations"
          repeat_command="1" use_index="1" number_of_elements_per_command="4"
          number_of_elements="0" default_values="none">
        <Documentation>
          Per anchor, in anchor order: rotation axis x, y, z and angle in degrees (not wrapped: 720 is two full
          turns). Anchors without an entry are not rotated. A zero axis is only valid with a zero angle.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AnchorScales" command="SetAnchorScale"
          clean_command="RemoveAllAnchorScales" set_number_command="SetNumberOfAnchorScales"
          repeat_command="1" use_index="1" number_of_elements_per_command="1"
          number_of_elements="0" default_values="none">
        <Documentation>Per anchor: uniform scale, > 0. Anchors without an entry keep scale 1.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AnchorTranslations" command="SetAnchorTranslation"
          clean_command="RemoveAllAnchorTranslations" set_number_command="SetNumberOfAnchorTranslations"
          repeat_command="1" use_index="1" number_of_elements_per_command="3"
          number_of_elements="0" default_values="none">
        <Documentation>
          Per anchor: translation x, y, z, used when the anchor is pinned (its points go to c + t + T (x - c),
          c the mean of its rest points).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="DragAnchor" command="SetDragAnchor" number_of_elements="1" default_values="-1">
        <IntRangeDomain name="range" min="-1"/>
        <Documentation>
          Drag and drop (-1: off): this anchor's centroid is moved to TargetPosition and its rotation is found
          automatically, the one that best preserves the shape (Functional); its AnchorRotations entry is
          ignored. The drag anchor is pinned automatically. Moving the target is an update: each evaluation of
          the angle search is a blend plus back-substitution on the existing factorizations.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TargetPosition" command="SetTargetPosition" number_of_elements="3"
          default_values="0 0 0">
        <BoundsDomain name="range" mode="normal" default_mode="mid">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          Where the drag anchor's centroid goes. In the render view it is the handle widget: drag it with the
          mouse (or press P over the surface). DragAnchorCentroid gives the anchor's rest centroid, the
          neutral position of the handle.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="RotationAxisMode" command="SetRotationAxisMode" number_of_elements="1"
          default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto"/>
          <Entry value="1" text="Fixed"/>
          <Entry value="2" text="Free"/>
        </EnumerationDomain>
        <Documentation>
          Auto: the normal of the plane through the first pinned anchor's centroid (without one, the mean of
          the points), the drag anchor's centroid and the target (RotationAxis with a warning when they are
          collinear). Fixed: RotationAxis (e.g. the view direction). Free: the full 3-D rotation, searched from
          the Auto solution and never worse than it.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RotationAxis" command="SetRotationAxis" number_of_elements="3"
          default_values="0 0 1">
        <Documentation>The rotation axis of Fixed mode and of Auto's collinear fallback; not zero.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Functional" command="SetFunctional" number_of_elements="4"
          default_values="1 0 0 0">
        <DoubleRangeDomain name="range" min="0 0 0 0"/>
        <Documentation>
          Weights (>= 0, not all 0) of the energies the drag rotation minimizes: Area (sum over faces of
          (psi (A - A'))^2), Volume ((V - V')^2), Shape (sum of (psi |S - I|_F)^2, S the stretch of the face's
          deformation gradient) and Angle (sum over dual edges of (phi (alpha - alpha'))^2, alpha the dihedral
          angle). The terms have different units: mix them with weights scaled to the mesh.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="AngleSolver" command="SetAngleSolver" number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="BruteForce"/>
          <Entry value="1" text="BinarySearch"/>
          <Entry value="2" text="Parabolic"/>
        </EnumerationDomain>
        <Documentation>
          How the drag angle is searched: BruteForce (BruteForceSamples angles over AngleRange), BinarySearch
          (a coarse bracket, then bisection on the derivative's sign) or Parabolic (a coarse bracket, then
          safeguarded parabola fitting; the fastest).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BruteForceSamples" command="SetBruteForceSamples" number_of_elements="1"
          default_values="360" panel_visibility="advanced">
        <IntRangeDomain name="range" min="2"/>
        <Documentation>Angles sampled by BruteForce over AngleRange, both ends included.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AngleRange" command="SetAngleRange" number_of_elements="2"
          default_values="-3.141592653589793 3.141592653589793" panel_visibility="advanced">
        <Documentation>The searched angles, radians (min &lt; max).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CoarseSamples" command="SetCoarseSamples" number_of_elements="1"
          default_values="13" panel_visibility="advanced">
        <IntRangeDomain name="range" min="2"/>
        <Documentation>Samples of the coarse bracket of BinarySearch and Parabolic over AngleRange.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ParallelSolver" command="SetParallelSolver" number_of_elements="1"
          default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Gather"/>
          <Entry value="1" text="Distributed"/>
        </EnumerationDomain>
        <Documentation>
          Under MPI (pvbatch, pvserver on more than one rank): Gather factors and solves the whole mesh on rank 0;
          Distributed spreads the factors and the solves over every rank with MUMPS (the mesh is still gathered on
          rank 0). Same results. Without MUMPS in the build Distributed warns once and gathers. Changing it
          refactors.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DragAnchorCentroid" command="GetDragAnchorCentroid" information_only="1"
          number_of_elements="3" default_values="0 0 0">
        <SimpleDoubleInformationHelper/>
        <Documentation>The drag anchor's rest centroid in the last execution (read-only).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AnchorCentroids" command="GetAnchorCentroids" information_only="1"
          si_class="vtkSIDataArrayProperty" number_of_elements="0" number_of_elements_per_command="3"
          repeat_command="1">
        <Documentation>
          The rest centroids of all anchors in the last execution, x y z per anchor (read-only). The GUI
          starts the drag handle (TargetPosition) at entry DragAnchor.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ActiveAnchor" command="SetActiveAnchor" number_of_elements="1" default_values="-1">
        <IntRangeDomain name="range" min="-1"/>
        <Documentation>
          The anchor edited with the box widget in the render view (-1: none). Its rotation, scale and
          translation then come from the box (ActiveAnchorRotation/Scale/Position) instead of the
          AnchorRotations/AnchorScales/AnchorTranslations tables: turn and scale the box in 3D and the mesh
          follows (with auto-apply). An update, not a re-preparation.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ActiveAnchorPosition" command="SetActiveAnchorPosition" number_of_elements="3"
          default_values="0 0 0" panel_visibility="advanced">
        <Documentation>The box's translation: the active anchor's translation (used when it is pinned).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ActiveAnchorRotation" command="SetActiveAnchorRotation" number_of_elements="3"
          default_values="0 0 0" panel_visibility="advanced">
        <Documentation>
          The box's orientation, Euler angles in degrees (applied as vtkTransform RotateZ, RotateX, RotateY):
          the active anchor's rotation.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ActiveAnchorScale" command="SetActiveAnchorScale" number_of_elements="3"
          default_values="1 1 1" panel_visibility="advanced">
        <Documentation>
          The box's scale: the active anchor's uniform scale is the geometric mean (sx sy sz)^(1/3).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PinnedAnchors" command="AddPinnedAnchor"
          clean_command="RemoveAllPinnedAnchors" repeat_command="1" number_of_elements_per_command="1"
          number_of_elements="0" default_values="none">
        <Documentation>
          Indices of the anchors whose points are fixed (at c + t + T (x - c)). Unpinned anchors prescribe only
          the transform of their faces; without any pinned anchor, the centroid of the lowest-numbered anchor
          of each connected component stays in place.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="ShearStiffness" command="SetInputArrayToProcess"
          number_of_elements="5" element_types="0 0 0 0 2" default_values="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="scalar_arrays"
            none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Shear stiffness (> 0): a cell scalar (per face) or a point scalar (a face takes the mean of its three
          points). None means 1 everywhere. Low values let faces shear and stretch.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BendingStiffness" command="SetInputArrayToProcess"
          number_of_elements="5" element_types="0 0 0 0 2" default_values="1">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="bending_arrays"
            none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Bending stiffness (> 0) per dual edge (face pair across a mesh edge): a point scalar (mean of the
          edge's two points), a cell scalar (mean of the two faces), or a 3-component cell array with one value
          per face edge (component c is edge (v_c, v_c+1); mean of the two faces' values), as LearnStiffness
          writes it. None: derived from the shear stiffness if one is given, else 1. Low values let the
          rotation change quickly (joints); high values keep a region rigid.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="AnchorIdArray" command="SetAnchorIdArray" number_of_elements="1"
          default_values="AnchorId" panel_visibility="advanced">
        <ArrayListDomain name="array_list" input_domain_name="cell_arrays">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Used only when no selection is connected: an integer cell array giving each cell's anchor
          (>= 0: anchor index, &lt; 0: free).
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="OutputWeights" command="SetOutputWeights" number_of_elements="1"
          default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Also output cell data BlendWeights (one component per anchor) to see the propagation.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutputPointsPrecision" command="SetOutputPointsPrecision" number_of_elements="1"
          default_values="1" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Single"/>
          <Entry value="1" text="Double"/>
          <Entry value="2" text="Same as input"/>
        </EnumerationDomain>
        <Documentation>
          The precision of the output points. Double (default): the solve runs in double precision, and OBJ and STL
          readers give float points whose rounding would hide it. Same as input: the input points' type.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MergePoints" command="SetMergePoints" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>
          Treat coincident points, and points on open (boundary) edges closer than MergeTolerance, as one vertex, so the seams of textured OBJ files (one point per
          vertex and texture coordinate), triangle soups and meshes split into patches deform as one surface. The
          output keeps the input's points, cells and arrays; coincident points end at the same position. A point
          stiffness array takes the mean over the merged points. Turn off to let coincident points move apart
          (a cut that should open).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MergeTolerance" command="SetMergeTolerance" number_of_elements="1"
          default_values="1e-6" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>
          The merge distance of MergePoints as a fraction of the input's bounding-box diagonal (like Clean's
          Tolerance); 0 merges exactly coincident points only.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="MergePoints" value="1"/>
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="FreeComponents" command="SetFreeComponents" number_of_elements="1"
          default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Follow"/>
          <Entry value="1" text="KeepAtRest"/>
        </EnumerationDomain>
        <Documentation>
          What a connected part without an anchor does (eyes, teeth, buttons). Follow: it moves rigidly with the
          anchored surface nearest to it at rest, attached at its closest point q on face f (every point x goes to
          q' + s R (x - q), with q' the deformed q and s R the rotation and scale of f's deformation). KeepAtRest:
          it stays where it is.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FactorizationCount" command="GetFactorizationCount" information_only="1"
          number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>How many times the two systems were factored (cache misses); read-only.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ParallelSolverInUse" command="GetParallelSolverInUse" information_only="1"
          number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>The last execution's parallel solve: 1 Distributed (MUMPS), 0 otherwise; read-only.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfAnchors" command="GetNumberOfAnchors" information_only="1"
          number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>Anchors found in the last execution; read-only.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Anchors">
        <Property name="Selection"/>
        <Property name="AnchorRotations"/>
        <Property name="AnchorScales"/>
        <Property name="AnchorTranslations"/>
        <Property name="PinnedAnchors"/>
        <Property name="ActiveAnchor"/>
        <Property name="AnchorIdArray"/>
      </PropertyGroup>
      <PropertyGroup label="Drag">
        <Property name="DragAnchor"/>
        <Property name="RotationAxisMode"/>
        <Property name="RotationAxis"/>
        <Property name="Functional"/>
      </PropertyGroup>
      <PropertyGroup label="Drag target (handle widget)" panel_widget="InteractiveHandle">
        <Property function="WorldPosition" name="TargetPosition"/>
        <Property function="Input" name="Input"/>
        <Hints>
          <!-- the handle only while dragging -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="DragAnchor" value="-1"
              inverse="1"/>
        </Hints>
      </PropertyGroup>
      <PropertyGroup label="Solver">
        <Property name="AngleSolver"/>
        <Property name="BruteForceSamples"/>
        <Property name="AngleRange"/>
        <Property name="CoarseSamples"/>
        <Property name="RegionOfInterest"/>
        <Property name="ParallelSolver"/>
      </PropertyGroup>
      <PropertyGroup label="Active anchor (box widget)" panel_widget="InteractiveBox">
        <Property function="Position" name="ActiveAnchorPosition"/>
        <Property function="Rotation" name="ActiveAnchorRotation"/>
        <Property function="Scale" name="ActiveAnchorScale"/>
        <Property function="Input" name="Input"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ActiveAnchor" value="-1"
              inverse="1"/>
        </Hints>
      </PropertyGroup>
      <PropertyGroup label="Stiffness">
        <Property name="ShearStiffness"/>
        <Property name="BendingStiffness"/>
      </PropertyGroup>
      <PropertyGroup label="Real meshes">
        <Property name="MergePoints"/>
        <Property name="MergeTolerance"/>
        <Property name="FreeComponents"/>
      </PropertyGroup>
      <PropertyGroup label="Output">
        <Property name="OutputWeights"/>
        <Property name="OutputPointsPrecision"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Material Deformation"/>
        <InitializationHelper class="vtkSMExtractSelectionProxyInitializationHelper"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
