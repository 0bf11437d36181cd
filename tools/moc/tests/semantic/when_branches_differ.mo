model M
  discrete Real a;
  discrete Real b;
equation
  when time > 1 then
    a = 1;
    b = 1;
  elsewhen time > 2 then
    a = 2;
  end when;
end M;
