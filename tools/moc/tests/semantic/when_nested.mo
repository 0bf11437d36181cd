model M
  discrete Real a;
equation
  when time > 1 then
    when time > 2 then
      a = 1;
    end when;
  end when;
end M;
