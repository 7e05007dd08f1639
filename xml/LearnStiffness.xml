<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="LearnStiffness" class="vtkLearnStiffness" label="Learn Stiffness">
      <Documentation short_help="Learn bending and shear stiffness from example poses."
                     long_help="Learns per-edge bending and per-face shear stiffness of a reference triangle mesh from deformed example poses with the same triangles (Popa, Julius and Sheffer), as fields that Material Deform reads directly.">
        For every face and pose the filter takes the Sumner-Popovic deformation gradient and its polar
        decomposition T = S Q. Raw bending of two faces sharing an edge is the largest ||Q_i - Q_j||^2 over
        the poses, raw shear of a face the largest ||S - I||^2. Raw values above their (100 - Percentile)-th
        percentile are clamped and everything is scaled to [Epsilon, 1]: regions that bend or stretch in the
        examples get low stiffness, rigid regions 1. Output port 0: the reference mesh with cell data
        ShearStiffness (1 component), BendingStiffness (3 components, one per face edge) and point data
        BendingStiffness (and BendingStiffnessX/Y/Z with Anisotropic). Output port 1: the mesh edges as lines
        with cell data BendingStiffness, for display. Feed port 0 into Material Deform with
        BendingStiffness = CELLS BendingStiffness and ShearStiffness = CELLS ShearStiffness.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>
          The reference (rest) mesh: triangles (vertices and lines are passed through with stiffness 1;
          polygons and strips are an error, apply Triangulate first). Use a different reader than the one
          holding the poses.
        </Documentation>
      </InputProperty>
      <InputProperty name="Poses" command="AddInputConnection" clean_command="RemoveAllPoses" port_index="1"
          multiple_input="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>
          The deformed poses, each with the reference's number of points and the same triangles. Either
          several connections (one pose each), or exactly one source with time steps (a file series such as
          cat-01.obj ... cat-09.obj opened together, a .pvd collection, any reader with time): then every time
          step is one pose, and the filter visits them all itself, like Temporal Statistics.
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Percentile" command="SetPercentile" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>
          Outlier clamp p in percent: raw values above their (100 - p)-th percentile (numpy's linear
          interpolation) are clamped to it before scaling, so a few extreme edges or faces do not squeeze all
          others towards 1. 0 disables the clamp.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Epsilon" command="SetEpsilon" number_of_elements="1" default_values="0.01">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>
          The smallest stiffness, in (0, 1]: the learned values are scaled to [Epsilon, 1]
          (1 - (1 - Epsilon) raw / max raw). Must be > 0, since Material Deform rejects stiffness 0.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Anisotropic" command="SetAnisotropic" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
          Also learn three per-axis bending fields BendingStiffnessX, BendingStiffnessY, BendingStiffnessZ
          (cell data, 3 components per face edge): each edge's raw bending split over the global X, Y and Z
          axes by the rotation vector of the relative rotation of its two faces (its squared unit-axis
          components), each scaled by the isotropic rule applied to that axis alone (its own clamp and max).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MergePoints" command="SetMergePoints" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>
          Treat coincident reference points, and those on open edges closer than MergeTolerance, as one vertex, so the seams of textured OBJ files (one
          point per vertex and texture coordinate), triangle soups and meshes split into patches learn as one
          surface (bending is learned across the seams). The groups are found on the reference and applied to
          every pose, which must still have the reference's points and triangles. The outputs keep the
          reference's points and cells; every point of a group gets the same point value. Triangles whose corners
          merge are left out (stiffness 1, with a warning).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MergeTolerance" command="SetMergeTolerance" number_of_elements="1"
          default_values="1e-6" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>
          The merge distance of MergePoints as a fraction of the reference's bounding-box diagonal (like Clean's
          Tolerance); 0 merges exactly coincident points only.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="MergePoints" value="1"/>
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfPosesLearned" command="GetNumberOfPosesLearned" information_only="1"
          number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>How many poses the last execution learned from (0 after an error); read-only.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Poses">
        <Property name="Poses"/>
        <Property name="NumberOfPosesLearned"/>
      </PropertyGroup>
      <PropertyGroup label="Learning">
        <Property name="Percentile"/>
        <Property name="Epsilon"/>
        <Property name="Anisotropic"/>
      </PropertyGroup>
      <PropertyGroup label="Real meshes">
        <Property name="MergePoints"/>
        <Property name="MergeTolerance"/>
      </PropertyGroup>
      <OutputPort name="Stiffness" index="0"/>
      <OutputPort name="Edges" index="1"/>
      <Hints>
        <ShowInMenu category="Material Deformation"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <!-- ParaView 5.11's OBJ reader ("objreader") reads one file; this wraps the same reader in
       ParaView's file-series reader so that a list of poses (cat-01.obj ... cat-09.obj) opens as
       one time series, in the GUI and with OpenDataFile([...]). Same layout as 5.11's
       LegacyVTKFileReader (readers.xml). -->
  <ProxyGroup name="internal_sources">
    <Proxy name="MaterialDeformOBJReaderCore" class="vtkOBJReader" label="Wavefront OBJ Reader">
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0"
          panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The OBJ file of one time step.</Documentation>
      </StringVectorProperty>
    </Proxy>
  </ProxyGroup>
  <ProxyGroup name="sources">
    <SourceProxy name="OBJSeriesReader" class="vtkFileSeriesReader" si_class="vtkSIMetaReaderProxy"
        file_name_method="SetFileName" label="Wavefront OBJ Series Reader">
      <Documentation short_help="Read a series of Wavefront .obj files as time steps."
                     long_help="Reads Wavefront .obj files (ParaView's OBJ reader) as a file series: one file per time step.">
        Reads one or more Wavefront .obj files with ParaView's OBJ reader; several files become one time
        series (time values 0, 1, 2, ... in file order), as Learn Stiffness expects for a set of poses.
        Registered by the MaterialDeformation plugin.
      </Documentation>
      <SubProxy>
        <Proxy name="Reader" proxygroup="internal_sources" proxyname="MaterialDeformOBJReaderCore"/>
      </SubProxy>
      <StringVectorProperty name="FileNameInfo" command="GetCurrentFileName" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>The file of the current time step.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FileNames" command="AddFileName" clean_command="RemoveAllFileNames"
          information_property="FileNameInfo" number_of_elements="1" repeat_command="1" animateable="0"
          panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>
          The list of .obj files. With more than one file the reader is a file series: one file per time step.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>Available time step values (one per file).</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="obj obj.series" file_description="Wavefront OBJ Files (series)"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
