function f
  input Real u;
  output Real y;
algorithm
  when u > 1 then
    y := 1;
  end when;
end f;
