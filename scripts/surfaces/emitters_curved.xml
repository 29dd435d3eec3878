<scene version="3.0.0">
  <!-- sphere and cylinder area emitters, a textured spot, a rotated and scaled environment map, hide_emitters off. -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,0.8,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8,0.8,0.75"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><rotate x="1" angle="-90"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><translate z="-1"/><translate y="1"/></transform><ref id="white"/></shape>
  <emitter type="envmap"><string name="filename" value="/work/shared/scenes/hdri/royal_esplanade_1k.hdr"/><float name="scale" value="0.7"/>
    <transform name="to_world"><rotate y="1" angle="70"/><rotate x="1" angle="15"/></transform></emitter>
  <emitter type="spot"><rgb name="intensity" value="6"/><float name="cutoff_angle" value="30"/>
    <texture type="bitmap" name="texture"><string name="filename" value="colours.png"/></texture>
    <transform name="to_world"><lookat origin="0.6,1.9,1.2" target="-0.2,0,-0.3" up="0,1,0"/></transform></emitter>
  <shape type="sphere"><point name="center" x="-0.6" y="1.2" z="-0.3"/><float name="radius" value="0.12"/>
    <emitter type="area"><rgb name="radiance" value="15,10,6"/></emitter></shape>
  <shape type="cylinder"><point name="p0" x="0.7" y="0.1" z="-0.6"/><point name="p1" x="0.5" y="1.2" z="-0.4"/><float name="radius" value="0.05"/>
    <emitter type="area"><rgb name="radiance" value="4,8,12"/></emitter></shape>
  <shape type="sphere"><point name="center" x="0" y="0.35" z="0.1"/><float name="radius" value="0.35"/>
    <bsdf type="roughconductor"><string name="material" value="Au"/>
      <texture type="checkerboard" name="alpha"><rgb name="color0" value="0.05"/><rgb name="color1" value="0.4"/>
        <transform name="to_uv"><scale x="5" y="3"/></transform></texture></bsdf></shape>
  <shape type="cube"><transform name="to_world"><scale value="0.2"/><rotate y="1" angle="20"/><translate x="0.6" y="0.22" z="0.5"/></transform>
    <bsdf type="dielectric"><float name="int_ior" value="1.5"/>
      <texture type="bitmap" name="specular_transmittance"><string name="filename" value="colours.png"/></texture></bsdf></shape>
</scene>
