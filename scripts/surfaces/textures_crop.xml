<scene version="3.0.0">
  <!-- grey, RGBA and EXR bitmaps (raw and sRGB, alpha as a mask's opacity), a rotated to_uv, textured anisotropic roughness, a cropped film. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,0.8,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="50"/><integer name="height" value="40"/>
      <integer name="crop_offset_x" value="6"/><integer name="crop_offset_y" value="5"/><integer name="crop_width" value="40"/><integer name="crop_height" value="32"/>
      <rfilter type="box"/></film>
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
  <shape type="rectangle"><transform name="to_world"><scale x="0.35" y="0.45"/><translate x="-0.7" y="0.9" z="-0.5"/></transform>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="grey.png"/>
      <transform name="to_uv"><rotate z="1" angle="30"/><scale x="1.5" y="1.5"/></transform></texture></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale x="0.35" y="0.45"/><translate x="0" y="0.9" z="-0.5"/></transform>
    <bsdf type="mask"><texture type="bitmap" name="opacity"><string name="filename" value="cutout.png"/></texture>
      <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="cutout.png"/></texture></bsdf></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale x="0.35" y="0.45"/><translate x="0.7" y="0.9" z="-0.5"/></transform>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="bright.exr"/></texture></bsdf></shape>
  <shape type="sphere"><point name="center" x="-0.35" y="0.3" z="0.4"/><float name="radius" value="0.3"/>
    <bsdf type="roughconductor"><string name="material" value="Cu"/>
      <texture type="bitmap" name="alpha_u"><string name="filename" value="grey.png"/><boolean name="raw" value="true"/></texture>
      <float name="alpha_v" value="0.05"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.4" y="0.3" z="0.4"/><float name="radius" value="0.3"/>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="grey.png"/><boolean name="raw" value="true"/></texture></bsdf></shape>
</scene>
