<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="PaintStiffness" class="vtkPaintStiffness" label="Paint Stiffness">
      <Documentation short_help="Paint a stiffness field over a selection, with a smooth falloff along the surface."
                     long_help="The stiffness paint brush: writes a 1-component stiffness array (point or cell data) that Material Deform and Anisotropic Deform read directly as shear or bending stiffness.">
        Paints the array ArrayName over the selected cells (or their points): with Value (Source
        Constant), with a value that follows the shape's local radius (Source Girth: thick parts stiff,
        thin parts flexible, as a tentacle) or with a scalar array remapped to a stiffness range (Source
        Texture). Mode combines the target with the existing value (Set, Multiply, Min, Max). Falloff
        blends the stroke to the existing value over a distance measured along the surface (fast
        marching), 0 for a hard edge; everything at and beyond that distance is left bit-identical.
        Without a selection every cell (or point) is painted, so chained Paint Stiffness filters layer
        strokes. Where the array did not exist yet, the stroke paints over DefaultValue. Output: the
        input with the painted array (double, all values finite and > 0) as active scalars.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <InputArrayDomain name="texture_arrays" attribute_type="any" number_of_components="1" optional="1"/>
        <Documentation>
          The triangle mesh to paint (polygons and strips are triangulated internally for the distances; the
          output keeps the input's cells).
        </Documentation>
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
          Where to paint: any selection (ids, frustum, blocks...), converted to cells as Material Deform does (a
          point selection selects the faces whose three points are all selected). With Association Points the
          points of the selected cells are painted. Optional: without it every cell or point is painted.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="ArrayName" command="SetArrayName" number_of_elements="1"
          default_values="Stiffness">
        <Documentation>
          The stiffness array to paint: an existing 1-component array (values > 0) is painted over, a missing
          one is created with DefaultValue outside the stroke. Pick it in Material Deform's ShearStiffness or
          BendingStiffness.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Association" command="SetAssociation" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Points"/>
          <Entry value="1" text="Cells"/>
        </EnumerationDomain>
        <Documentation>
          Paint point data or cell data (a point field gives each dual edge the mean of its two points, a cell
          field the mean of its two faces).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Source" command="SetSource" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Constant"/>
          <Entry value="1" text="Girth"/>
          <Entry value="2" text="Texture"/>
        </EnumerationDomain>
        <Documentation>
          The stroke's target. Constant: Value. Girth: the local radius of the shape (the radius of the largest
          ball inside it touching the surface at the point, i.e. the distance to its skeleton), mapped linearly
          from the mesh's thinnest to thickest part onto StiffnessRange. Texture: the scalar TextureArray mapped
          linearly from TextureRange onto StiffnessRange (clamped).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Value" command="SetValue" number_of_elements="1" default_values="10">
        <DoubleRangeDomain name="range" min="1e-6"/>
        <Documentation>The stiffness painted with Source Constant; must be > 0.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Source" value="0"/>
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="Mode" command="SetMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Set"/>
          <Entry value="1" text="Multiply"/>
          <Entry value="2" text="Min"/>
          <Entry value="3" text="Max"/>
        </EnumerationDomain>
        <Documentation>
          How the target combines with the existing value: replace it (Set), scale it (Multiply), or keep the
          smaller (Min) or larger (Max) of the two.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Falloff" command="SetFalloff" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>
          Distance along the surface (in the mesh's units) over which the stroke fades from the selection to the
          existing value, with a smoothstep profile. 0: a hard edge (only the selection changes).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FalloffBlend" command="SetFalloffBlend" number_of_elements="1" default_values="0"
          panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Linear"/>
          <Entry value="1" text="Geometric"/>
        </EnumerationDomain>
        <Documentation>
          Interpolation inside the falloff: Linear (old + w (new - old)) or Geometric (old^(1-w) new^w, even
          steps in the stiffness ratio, e.g. 1, 10, 100 over a 1 to 100 stroke).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DefaultValue" command="SetDefaultValue" number_of_elements="1"
          default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1e-6"/>
        <Documentation>The stiffness of cells or points where the array did not exist yet; > 0.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="TextureArray" command="SetInputArrayToProcess" number_of_elements="5"
          element_types="0 0 0 0 2" default_values="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="texture_arrays"
            none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Source Texture: the scalar array (point or cell data, 1 component, finite) that sets the stiffness, e.g.
          an image's intensity probed onto the mesh. Point values become a cell's mean, cell values a point's mean.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Source" value="2"/>
        </Hints>
      </StringVectorProperty>
      <DoubleVectorProperty name="TextureRange" command="SetTextureRange" number_of_elements="2"
          default_values="0 1">
        <Documentation>
          Source Texture: texture values from TextureRange[0] to TextureRange[1] map linearly onto StiffnessRange
          (clamped outside; a reversed range inverts the map). The two values must differ.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Source" value="2"/>
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="StiffnessRange" command="SetStiffnessRange" number_of_elements="2"
          default_values="0.1 1">
        <DoubleRangeDomain name="range" min="1e-6 1e-6"/>
        <Documentation>
          Source Girth or Texture: the stiffness at the low end (thinnest part, TextureRange[0]) and at the high
          end (thickest part, TextureRange[1]); both > 0.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Source" value="0"
              inverse="1"/>
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="OutputGirth" command="SetOutputGirth" number_of_elements="1" default_values="0"
          panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Source Girth: also output the local radius as the array Girth, to inspect it.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Source" value="1"/>
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="MergePoints" command="SetMergePoints" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>
          Treat coincident points, and points on open (boundary) edges closer than MergeTolerance, as one vertex, so the seams of textured OBJ files (one point per
          vertex and texture coordinate), triangle soups and meshes split into patches paint as one surface: the
          falloff distance and the girth cross the seams. The output keeps the input's points and cells; with
          Association Points every point of a group gets the same value (an existing array's differing values
          in a group are averaged, with a warning). Turn off to let a cut stop the falloff.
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
      <IntVectorProperty name="GirthComputations" command="GetGirthComputations" information_only="1"
          number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>How many times the girth was computed (cache misses); read-only.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Stroke">
        <Property name="Selection"/>
        <Property name="Mode"/>
        <Property name="Falloff"/>
        <Property name="FalloffBlend"/>
      </PropertyGroup>
      <PropertyGroup label="Array">
        <Property name="ArrayName"/>
        <Property name="Association"/>
        <Property name="DefaultValue"/>
      </PropertyGroup>
      <PropertyGroup label="Stiffness Source">
        <Property name="Source"/>
        <Property name="Value"/>
        <Property name="TextureArray"/>
        <Property name="TextureRange"/>
        <Property name="StiffnessRange"/>
        <Property name="OutputGirth"/>
      </PropertyGroup>
      <PropertyGroup label="Real meshes">
        <Property name="MergePoints"/>
        <Property name="MergeTolerance"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Material Deformation"/>
        <InitializationHelper class="vtkSMExtractSelectionProxyInitializationHelper"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
