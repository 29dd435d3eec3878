<scene version="3.0.0">
  <!-- OBJ and PLY meshes: smooth normals, texture coordinates (OBJ's v flipped), face_normals, vertex colours through mesh_attribute, a mesh emitter. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,0.8,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8,0.8,0.75"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><rotate x="1" angle="-90"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><translate z="-1"/><translate y="1"/></transform><ref id="white"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="12"/></emitter>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="0.2,0.25,0.3"/></emitter>
  <shape type="obj"><string name="filename" value="sheet.obj"/>
    <transform name="to_world"><scale value="0.8"/><rotate x="1" angle="-60"/><translate x="-0.5" y="0.5" z="0"/></transform>
    <bsdf type="twosided"><bsdf type="roughplastic"><float name="alpha" value="0.1"/>
      <texture type="bitmap" name="diffuse_reflectance"><string name="filename" value="colours.png"/><string name="filter_type" value="nearest"/></texture></bsdf></bsdf></shape>
  <shape type="ply"><string name="filename" value="sheet.ply"/>
    <transform name="to_world"><scale value="0.7"/><rotate y="1" angle="-30"/><translate x="0.55" y="0.7" z="-0.4"/></transform>
    <bsdf type="twosided"><bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_color"/></texture></bsdf></bsdf></shape>
  <shape type="obj"><string name="filename" value="sheet.obj"/><boolean name="face_normals" value="true"/>
    <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="-80"/><translate x="0.4" y="0.12" z="0.6"/></transform>
    <bsdf type="twosided"><bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.2"/></bsdf></bsdf></shape>
  <shape type="ply"><string name="filename" value="sheet.ply"/><boolean name="flip_normals" value="true"/>
    <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="90"/><translate x="-0.7" y="1.6" z="-0.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="3,2,1"/></emitter></shape>
</scene>
