<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="AnisotropicDeform" class="vtkAnisotropicDeform" label="Anisotropic Deform"
                 base_proxygroup="filters" base_proxyname="MaterialDeform">
      <Documentation short_help="Material Deform with per-axis bending stiffness."
                     long_help="Material-aware deformation where the bending stiffness depends on the rotation axis.">
        Everything Material Deform does (same anchors, properties, shear stiffness, caching and messages),
        plus three bending fields for rotations about three orthonormal axes (global X, Y, Z by default, or
        AxesFrame, or the rest mesh's principal axes). The anchors' rotation vectors are decomposed along
        the axes, each component is blended with its own weights, and the scales with the mean weight. With
        the three fields equal the result equals Material Deform's.
      </Documentation>
      <StringVectorProperty name="BendingStiffnessX" command="SetInputArrayToProcess"
          number_of_elements="5" element_types="0 0 0 0 2" default_values="2">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="bending_arrays"
            none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Bending stiffness against rotation about the first axis, read like BendingStiffness (point scalar,
          cell scalar, or 3-component cell per face edge). None: the component of BendingStiffnessXYZ, else
          the isotropic bending field.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BendingStiffnessY" command="SetInputArrayToProcess"
          number_of_elements="5" element_types="0 0 0 0 2" default_values="3">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="bending_arrays"
            none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Bending stiffness against rotation about the second axis (as BendingStiffnessX).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BendingStiffnessZ" command="SetInputArrayToProcess"
          number_of_elements="5" element_types="0 0 0 0 2" default_values="4">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="bending_arrays"
            none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Bending stiffness against rotation about the third axis (as BendingStiffnessX).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BendingStiffnessXYZ" command="SetInputArrayToProcess"
          number_of_elements="5" element_types="0 0 0 0 2" default_values="5">
        <ArrayListDomain name="array_list" attribute_type="Vectors" input_domain_name="bending_arrays"
            none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          One 3-component point or cell array, one component per axis; used for the axes whose own array is
          None.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="AxesFrame" command="SetAxesFrame" number_of_elements="9"
          default_values="1 0 0 0 1 0 0 0 1">
        <Documentation>
          The three orthonormal axes the rotations are decomposed in, row after row (first axis x y z, second
          axis, third axis). Validated to be orthonormal. A global frame makes the result depend on the
          model's orientation; attach the axes to the model (e.g. its principal axes) to avoid that.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="AxesFromPrincipalAxes" command="SetAxesFromPrincipalAxes" number_of_elements="1"
          default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
          Use the rest mesh's principal axes (area-weighted second moments, largest first) instead of
          AxesFrame, so that rotating the input rotates the result the same way.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="UsedAxesFrame" command="GetUsedAxesFrame" information_only="1"
          number_of_elements="9" default_values="1 0 0 0 1 0 0 0 1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The frame used by the last execution (read-only).</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Anisotropic bending">
        <Property name="BendingStiffnessX"/>
        <Property name="BendingStiffnessY"/>
        <Property name="BendingStiffnessZ"/>
        <Property name="BendingStiffnessXYZ"/>
        <Property name="AxesFrame"/>
        <Property name="AxesFromPrincipalAxes"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Material Deformation"/>
        <InitializationHelper class="vtkSMExtractSelectionProxyInitializationHelper"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
