<scene version="3.0.0">
  <!-- spectra given by wavelengths, a radiance spectrum, inline conductor spectra, fov_axis "smaller" on a tall film, hidden emitters. -->
  <integrator type="path"><integer name="max_depth" value="6"/><boolean name="hide_emitters" value="true"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/><string name="fov_axis" value="smaller"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,0.8,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="40"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8,0.8,0.75"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><rotate x="1" angle="-90"/></transform><ref id="white"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="1.2"/><translate z="-1"/><translate y="1"/></transform><ref id="white"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate y="2"/></transform>
    <emitter type="area"><spectrum name="radiance" value="400:6, 550:10, 700:14"/></emitter>
  </shape>
  <shape type="sphere"><point name="center" x="-0.5" y="0.4" z="0"/><float name="radius" value="0.4"/>
    <bsdf type="diffuse"><spectrum name="reflectance" value="400:0.1, 500:0.7, 600:0.3, 700:0.9"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.45" y="0.35" z="0.2"/><float name="radius" value="0.35"/>
    <bsdf type="roughconductor"><float name="alpha" value="0.2"/>
      <spectrum name="eta" value="400:1.5, 550:0.9, 700:0.3"/><spectrum name="k" value="400:2.0, 550:2.8, 700:4.0"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0" y="1.3" z="-0.4"/><float name="radius" value="0.15"/>
    <emitter type="area"><spectrum name="radiance" value="8"/></emitter></shape>
</scene>
